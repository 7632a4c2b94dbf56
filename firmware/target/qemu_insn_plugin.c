/* QEMU TCG plugin: counts the guest instructions executed inside an address range, and in total.
 *
 *   qemu-system-arm ... -plugin ./libdmc_qemu_insn_plugin.so,start=0x...,end=0x... -d plugin -D log.txt
 *
 * The range is [start, end). At exit it prints (qemu_plugin_outs, i.e. the qemu log enabled by -d plugin)
 *   insns_in_range: N
 *   insns_total: M
 * With pcs=FILE it also writes one line "0xPC COUNT" per executed instruction address inside the range
 * (the profile: check_target.sh maps the addresses to source functions with addr2line). A block that is
 * translated twice gets two counters for the same address; the lines are summed by the reader.
 * Every instruction gets an inline 64-bit add at translation time, so the counts are exact for every
 * executed instruction (including a translation block left early by an exception). The counters are
 * plain globals: correct for the single-vCPU Cortex-M machines this is used with.
 *
 * Debian's qemu-system-arm accepts -plugin but ships no qemu-plugin.h, so the plugin-API v1 entry points
 * used here are declared below (QEMU 7.2 include/qemu/qemu-plugin.h; only what this plugin calls). No glib. */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- plugin API v1 (subset) ------------------------------------------------------------------------ */
#define QEMU_PLUGIN_EXPORT __attribute__((visibility("default")))
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t; /* not inspected: left incomplete */
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn* insn, enum qemu_plugin_op op, void* ptr,
                                                uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
void qemu_plugin_outs(const char* string);

QEMU_PLUGIN_EXPORT int qemu_plugin_version = 1;
QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc, char** argv);
/* ----------------------------------------------------------------------------------------------------- */

static uint64_t range_start;
static uint64_t range_end;
static uint64_t insns_in_range;
static uint64_t insns_total;

/* Per-address counters for the profile (pcs=FILE): one heap node per translated in-range instruction. */
typedef struct pc_counter {
  uint64_t pc;
  uint64_t count;
  struct pc_counter* next;
} pc_counter;
static const char* pcs_path;
static pc_counter* pcs_head;
static bool pcs_out_of_memory;

static void count_pc(struct qemu_plugin_insn* insn, uint64_t pc) {
  pc_counter* n = calloc(1, sizeof *n);
  if (n == NULL) {
    pcs_out_of_memory = true;
    return;
  }
  n->pc = pc;
  n->next = pcs_head;
  pcs_head = n;
  qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &n->count, 1);
}

static void write_pcs(void) {
  FILE* f = fopen(pcs_path, "w");
  if (f == NULL || pcs_out_of_memory) {
    qemu_plugin_outs("pcs: FAILED (cannot write the profile file, or out of memory)\n");
    if (f) fclose(f);
    return;
  }
  for (const pc_counter* n = pcs_head; n; n = n->next)
    if (n->count) fprintf(f, "0x%" PRIx64 " %" PRIu64 "\n", n->pc, n->count);
  fclose(f);
}

static void on_tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    const uint64_t pc = qemu_plugin_insn_vaddr(insn);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &insns_total, 1);
    if (pc >= range_start && pc < range_end) {
      qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &insns_in_range, 1);
      if (pcs_path) count_pc(insn, pc);
    }
  }
}

static void plugin_exit(qemu_plugin_id_t id, void* userdata) {
  (void)id;
  (void)userdata;
  char line[128];
  snprintf(line, sizeof line, "insns_in_range: %" PRIu64 "\ninsns_total: %" PRIu64 "\n", insns_in_range, insns_total);
  qemu_plugin_outs(line);
  if (pcs_path) write_pcs();
}

static bool parse_u64(const char* s, uint64_t* out) {
  char* end = NULL;
  if (*s == '\0' || *s == '-') return false;
  const unsigned long long v = strtoull(s, &end, 0);
  if (*end != '\0') return false;
  *out = (uint64_t)v;
  return true;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc, char** argv) {
  (void)info;
  bool have_start = false, have_end = false;
  for (int i = 0; i < argc; ++i) {
    const char* a = argv[i];
    if (strncmp(a, "arg=", 4) == 0) a += 4; /* the pre-6.1 "-plugin lib,arg=start=..." spelling */
    if (strncmp(a, "start=", 6) == 0) {
      have_start = parse_u64(a + 6, &range_start);
      if (!have_start) fprintf(stderr, "dmc_qemu_insn_plugin: bad start address '%s'\n", a + 6);
    } else if (strncmp(a, "end=", 4) == 0) {
      have_end = parse_u64(a + 4, &range_end);
      if (!have_end) fprintf(stderr, "dmc_qemu_insn_plugin: bad end address '%s'\n", a + 4);
    } else if (strncmp(a, "pcs=", 4) == 0 && a[4] != '\0') {
      const size_t n = strlen(a + 4) + 1; /* argv is not promised to outlive the install call */
      char* copy = malloc(n);
      if (copy == NULL) return -1;
      memcpy(copy, a + 4, n);
      pcs_path = copy;
    } else {
      fprintf(stderr, "dmc_qemu_insn_plugin: unknown argument '%s' (expected start=0x...,end=0x...[,pcs=FILE])\n", a);
      return -1;
    }
  }
  if (!have_start || !have_end || range_end < range_start) {
    fprintf(stderr, "dmc_qemu_insn_plugin: need start=ADDR,end=ADDR with start <= end\n");
    return -1;
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_trans);
  qemu_plugin_register_atexit_cb(id, plugin_exit, NULL);
  return 0;
}

/* Writes firmware/target/vector_config.h: the four fixed-point joint configurations (and initial encoder
 * counts / angles) that vector_runner.c drives on the host and on the Cortex-M targets.
 *
 *   dmc_fw_gen_vector_config [OUT]      (stdout without OUT)
 *
 * The configurations are built the way a board would get them: dmc_fw_physical_defaults(), JAXON-like
 * motor / gear / limit values, dmc_fw_config_from_physical(). The header is committed so that the
 * target builds need no host program; the test firmware.vector_config_up_to_date regenerates it and
 * compares. Output is plain integers only (no floating-point text), so it is identical on every host
 * whose double arithmetic is IEEE binary64. */
#include <inttypes.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dmc_fw/config_host.h"
#include "dmc_fw/joint_controller.h"

#define N_JOINTS 4

typedef struct {
  const char* name;
  int joint_id;
  double gear_ratio, torque_max;
  double current_continuous;
  double adc_amp_range; /* +- A over the 12-bit ADC */
  double q_min, q_max, dq_max;
  double q_init;
  double i2t_limit, i2t_trip; /* A^2 s; 0: the defaults */
  uint16_t encoder_init;
} joint_spec;

/* JAXON-class leg and arm joints: Kt 0.0205 Nm/A, R 0.2 ohm, L 50 uH, 80 V bus for all of them.
 * current_max = torque_max / (Kt r): the torque limit and the current limit coincide. */
static const joint_spec joints[N_JOINTS] = {
    {"hip pitch", 2, 240.0, 492.0, 30.0, 125.0, -2.4, 1.0, 14.0, -0.35, 0.0, 0.0, 0x1234u},
    {"knee pitch", 3, 240.0, 492.0, 30.0, 125.0, 0.0, 2.6, 14.0, 0.70, 0.0, 0.0, 0xFFC0u},
    {"ankle roll", 5, 241.5, 248.0, 15.0, 62.5, -0.6, 0.6, 14.0, 0.02, 0.0, 0.0, 0x8000u},
    /* a deliberately small I^2 t budget, so that derating and the thermal fault happen within the run */
    {"shoulder pitch", 16, 460.8, 472.0, 15.0, 62.5, -3.1, 1.5, 7.5, 0.25, 1.0, 2.0, 0x0000u},
};

static int build(const joint_spec* j, dmc_fw_config* c, int32_t* q0) {
  dmc_fw_physical_config p;
  dmc_fw_physical_defaults(&p);
  p.joint_id = j->joint_id;
  p.torque_constant = 0.0205;
  p.resistance = 0.2;
  p.inductance = 5.0e-5;
  p.gear_ratio = j->gear_ratio;
  p.torque_max = j->torque_max;
  p.current_max = j->torque_max / (p.torque_constant * j->gear_ratio);
  p.current_continuous = j->current_continuous;
  p.current_trip = 1.15 * p.current_max;
  p.adc_amp_per_count = 2.0 * j->adc_amp_range / 4096.0;
  p.vbus_volt_per_count = 100.0 / 4096.0; /* 80 V nominal = 3277 counts */
  p.vbus_min = 40.0;
  p.vbus_max = 95.0;
  p.q_min = j->q_min;
  p.q_max = j->q_max;
  p.dq_max = j->dq_max;
  p.friction_comp_coulomb = 1.6; /* 80 % of a 2 Nm / 1 Nm s/rad gear */
  p.friction_comp_viscous = 0.8;
  p.friction_comp_band = 0.05;
  p.friction_comp_max = 3.2;
  if (j->i2t_limit > 0.0) {
    p.i2t_limit = j->i2t_limit;
    p.i2t_trip = j->i2t_trip;
  }
  char err[256];
  if (dmc_fw_config_from_physical(&p, c, err, sizeof err) != 0) {
    fprintf(stderr, "gen_vector_config: joint '%s': %s\n", j->name, err);
    return -1;
  }
  if (dmc_fw_to_q(j->q_init, 24, q0) != 0) {
    fprintf(stderr, "gen_vector_config: joint '%s': q_init does not fit Q8.24\n", j->name);
    return -1;
  }
  return 0;
}

/* Every field of dmc_fw_config after magic, joint_id and reserved, in the order written: one row per field
 * (the kind picks the literal), so a new field is one new row. */
typedef enum { FIELD_I32, FIELD_U32, FIELD_I64, FIELD_U16 } field_kind;
typedef struct {
  const char* name;
  size_t offset;
  field_kind kind;
} field_spec;

#define FIELD(f, kind) {#f, offsetof(dmc_fw_config, f), kind}
static const field_spec config_fields[] = {
    FIELD(tick_rate_hz, FIELD_I32),           FIELD(rad_per_count_q48, FIELD_I32),
    FIELD(vel_per_count_q32, FIELD_I32),      FIELD(encoder_max_step, FIELD_I32),
    FIELD(vel_alpha_q30, FIELD_I32),          FIELD(amp_per_count_q24, FIELD_I32),
    FIELD(adc_offset_nominal, FIELD_I32),     FIELD(adc_max, FIELD_I32),
    FIELD(adc_calibration_ticks, FIELD_I32),  FIELD(adc_offset_tolerance, FIELD_I32),
    FIELD(volt_per_count_q24, FIELD_I32),     FIELD(inv_kt_r_q16, FIELD_I32),
    FIELD(kt_r_q16, FIELD_I32),               FIELD(ke_r_q16, FIELD_I32),
    FIELD(resistance_q16, FIELD_I32),         FIELD(pi_kp_q16, FIELD_I32),
    FIELD(pi_ki_q16, FIELD_I32),              FIELD(duty_max_q15, FIELD_I32),
    FIELD(current_max_q16, FIELD_I32),        FIELD(current_continuous_q16, FIELD_I32),
    FIELD(current_trip_q16, FIELD_I32),       FIELD(torque_max_q16, FIELD_I32),
    FIELD(q_min_q24, FIELD_I32),              FIELD(q_max_q24, FIELD_I32),
    FIELD(q_margin_q24, FIELD_I32),           FIELD(dq_max_q16, FIELD_I32),
    FIELD(kp_max_q16, FIELD_I32),             FIELD(kd_max_q16, FIELD_I32),
    FIELD(damp_kd_q16, FIELD_I32),            FIELD(vbus_min_q16, FIELD_I32),
    FIELD(vbus_max_q16, FIELD_I32),           FIELD(i2t_limit_q16, FIELD_I64),
    FIELD(i2_continuous_q16, FIELD_I64),      FIELD(i2t_trip_q16, FIELD_I64),
    FIELD(fc_coulomb_q16, FIELD_I32),         FIELD(fc_viscous_q16, FIELD_I32),
    FIELD(fc_inv_band_q16, FIELD_I32),        FIELD(fc_max_q16, FIELD_I32),
    FIELD(inv_tick_rate_q32, FIELD_I32),      FIELD(watchdog_ticks, FIELD_U32),
    FIELD(extrapolation_ticks, FIELD_U32),    FIELD(blend_ticks, FIELD_U32),
    FIELD(overcurrent_ticks, FIELD_U16),      FIELD(adc_saturation_ticks, FIELD_U16),
};
#undef FIELD

static size_t field_size(field_kind k) { return k == FIELD_I64 ? 8u : k == FIELD_U16 ? 2u : 4u; }

/* One field as a literal that is valid C for every value, including the minimum of its type. */
static void emit_field(FILE* f, const dmc_fw_config* c, const field_spec* fs) {
  union {
    int32_t i32;
    uint32_t u32;
    int64_t i64;
    uint16_t u16;
  } v;
  memcpy(&v, (const unsigned char*)c + fs->offset, field_size(fs->kind));
  fprintf(f, "    .%s = ", fs->name);
  switch (fs->kind) {
    case FIELD_I32:
      if (v.i32 == INT32_MIN) fputs("INT32_MIN", f);
      else fprintf(f, "%" PRId32, v.i32);
      break;
    case FIELD_U32: fprintf(f, "%" PRIu32 "u", v.u32); break;
    case FIELD_I64:
      if (v.i64 == INT64_MIN) fputs("INT64_MIN", f);
      else fprintf(f, "INT64_C(%" PRId64 ")", v.i64);
      break;
    case FIELD_U16: fprintf(f, "%u", (unsigned)v.u16); break;
  }
  fputs(",\n", f);
}

/* The table must be the whole struct: sorted by offset, the fields after the header follow each other with
 * nothing between two of them but alignment padding, so that a field added to dmc_fw_config without a row
 * stops the generator (one that fits the struct's trailing padding is caught only by the layout version,
 * DMC_FW_CONFIG_MAGIC, which such a change must bump). The rows keep the order the header was always
 * written in. */
static int fields_cover_config(void) {
  enum { N = sizeof config_fields / sizeof config_fields[0] };
  const field_spec* by_offset[N];
  for (size_t i = 0; i < N; ++i) {
    size_t k = i;
    for (; k > 0 && by_offset[k - 1]->offset > config_fields[i].offset; --k) by_offset[k] = by_offset[k - 1];
    by_offset[k] = &config_fields[i];
  }
  size_t end = offsetof(dmc_fw_config, reserved) + sizeof(((dmc_fw_config*)0)->reserved);
  for (size_t i = 0; i < N; ++i) {
    const size_t size = field_size(by_offset[i]->kind), aligned = (end + size - 1u) / size * size;
    if (by_offset[i]->offset != aligned) {
      fprintf(stderr, "gen_vector_config: a dmc_fw_config field before '%s' has no row\n", by_offset[i]->name);
      return 0;
    }
    end = aligned + size;
  }
  if ((end + 7u) / 8u * 8u != sizeof(dmc_fw_config)) {
    fprintf(stderr, "gen_vector_config: dmc_fw_config fields after the last row have no row\n");
    return 0;
  }
  return 1;
}

static void emit_preamble(FILE* f) {
  fprintf(f,
          "/* GENERATED by firmware/target/gen_vector_config.c -- do not edit.\n"
          " * Regenerate: dmc_fw_gen_vector_config firmware/target/vector_config.h\n"
          " * (checked by the test firmware.vector_config_up_to_date). */\n"
          "#ifndef DMC_FW_VECTOR_CONFIG_H\n"
          "#define DMC_FW_VECTOR_CONFIG_H\n\n"
          "#include <stdint.h>\n\n"
          "#include \"dmc_fw/joint_controller.h\"\n\n"
          "#define DMC_VECTOR_JOINTS %d\n\n"
          "/* The generator wrote every field of this layout; a changed struct needs a regenerated header. */\n"
          "_Static_assert(DMC_FW_CONFIG_MAGIC == 0x%08" PRIX32 "u, \"vector_config.h: config layout version changed\");\n"
          "_Static_assert(sizeof(dmc_fw_config) == %u, \"vector_config.h: dmc_fw_config changed\");\n\n",
          N_JOINTS, (uint32_t)DMC_FW_CONFIG_MAGIC, (unsigned)sizeof(dmc_fw_config));
}

static void emit_config(FILE* f, const dmc_fw_config* c, const joint_spec* s) {
  fprintf(f, "  { /* %s: gear %.1f, %.0f Nm */\n", s->name, s->gear_ratio, s->torque_max);
  fprintf(f, "    .magic = 0x%08" PRIX32 "u,\n", c->magic);
  fprintf(f, "    .joint_id = %u,\n", (unsigned)c->joint_id);
  fprintf(f, "    .reserved = {%u, %u, %u},\n", (unsigned)c->reserved[0], (unsigned)c->reserved[1],
          (unsigned)c->reserved[2]);
  for (size_t i = 0; i < sizeof config_fields / sizeof config_fields[0]; ++i) emit_field(f, c, &config_fields[i]);
  fprintf(f, "  },\n");
}

static void emit(FILE* f, const dmc_fw_config* cs, const int32_t* q0) {
  emit_preamble(f);
  fprintf(f, "static const dmc_fw_config dmc_vector_config[DMC_VECTOR_JOINTS] = {\n");
  for (int j = 0; j < N_JOINTS; ++j) emit_config(f, &cs[j], &joints[j]);
  fprintf(f, "};\n\n");
  fprintf(f, "/* Raw motor-encoder counter and absolute joint angle (Q8.24 rad) at dmc_fw_init. */\n");
  fprintf(f, "static const uint16_t dmc_vector_encoder_init[DMC_VECTOR_JOINTS] = {");
  for (int j = 0; j < N_JOINTS; ++j) fprintf(f, "%s0x%04Xu", j ? ", " : "", (unsigned)joints[j].encoder_init);
  fprintf(f, "};\n");
  fprintf(f, "static const int32_t dmc_vector_q_init_q24[DMC_VECTOR_JOINTS] = {");
  for (int j = 0; j < N_JOINTS; ++j) fprintf(f, "%s%" PRId32, j ? ", " : "", q0[j]);
  fprintf(f, "};\n\n#endif /* DMC_FW_VECTOR_CONFIG_H */\n");
}

int main(int argc, char** argv) {
  if (argc > 2) {
    fprintf(stderr, "usage: %s [OUTPUT.h]\n", argv[0]);
    return 2;
  }
  if (!fields_cover_config()) return 1;
  dmc_fw_config cs[N_JOINTS];
  int32_t q0[N_JOINTS];
  memset(cs, 0, sizeof cs);
  for (int j = 0; j < N_JOINTS; ++j)
    if (build(&joints[j], &cs[j], &q0[j]) != 0) return 1;
  FILE* f = argc == 2 ? fopen(argv[1], "w") : stdout;
  if (f == NULL) {
    fprintf(stderr, "gen_vector_config: cannot write %s\n", argv[1]);
    return 1;
  }
  emit(f, cs, q0);
  if (ferror(f) || (f != stdout && fclose(f) != 0)) {
    fprintf(stderr, "gen_vector_config: write error\n");
    return 1;
  }
  return 0;
}

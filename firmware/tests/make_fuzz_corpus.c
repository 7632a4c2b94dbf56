/* Writes the frame fuzzer's seed corpus (firmware/tests/fuzz_corpus/): valid and near-valid frames, so that
 * libFuzzer starts from inputs the receiver accepts and mutates from there. Run by hand after a protocol
 * change (see run_fuzz.sh):  cc -std=c11 -Ifirmware/include firmware/tests/make_fuzz_corpus.c \
 *   firmware/src/protocol.c -o /tmp/mk && /tmp/mk firmware/tests/fuzz_corpus */
#include <stdio.h>
#include <string.h>

#include "dmc_fw/joint_controller.h"
#include "dmc_fw/protocol.h"

static const char* g_dir;

static void save(const char* name, const uint8_t* b, size_t n) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", g_dir, name);
  FILE* f = fopen(path, "wb");
  if (f == NULL || fwrite(b, 1, n, f) != n) {
    fprintf(stderr, "make_fuzz_corpus: cannot write %s\n", path);
    return;
  }
  fclose(f);
}

static size_t command(uint8_t* b, uint16_t seq, uint8_t mode, uint8_t flags, int32_t q, int32_t kp) {
  const dmc_fw_command c = {seq, mode, flags, q, 1 << 15, 5 << 16, kp, 1 << 16};
  return dmc_fw_encode_command(&c, 0, b, DMC_FW_COMMAND_FRAME_SIZE);
}

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  g_dir = argv[1];
  uint8_t b[4 * DMC_FW_COMMAND_FRAME_SIZE];
  size_t n = DMC_FW_COMMAND_FRAME_SIZE;
  static const uint8_t modes[] = {DMC_FW_MODE_OFF, DMC_FW_MODE_DAMP, DMC_FW_MODE_POSITION,
                                  DMC_FW_MODE_CURRENT_TORQUE, DMC_FW_MODE_BRAKE};
  static const char* names[] = {"cmd_off", "cmd_damp", "cmd_position", "cmd_torque", "cmd_brake"};
  for (size_t m = 0; m < sizeof modes; ++m) save(names[m], b, command(b, 7, modes[m], 0, 1 << 22, 20 << 16));
  save("cmd_torque_friction_comp", b, command(b, 7, DMC_FW_MODE_CURRENT_TORQUE, DMC_FW_FLAG_FRICTION_COMP, 1 << 22, 20 << 16));
  save("cmd_clear_faults", b, command(b, 7, DMC_FW_MODE_DAMP, DMC_FW_FLAG_CLEAR_FAULTS, 0, 0));
  /* A sequence: three newer frames, then a replay of the first (stale). */
  for (int k = 0; k < 3; ++k) command(b + k * n, (uint16_t)(10 + k), DMC_FW_MODE_CURRENT_TORQUE, 0, k << 20, 10 << 16);
  memcpy(b + 3 * n, b, n);
  save("seq_three_then_replay", b, 4 * n);
  /* Near-valid: each one step from an accepted frame. */
  command(b, 7, DMC_FW_MODE_POSITION, 0, 1 << 22, 20 << 16);
  b[12] ^= 0x10u; /* payload bit flipped: CRC mismatch */
  save("near_bad_crc", b, n);
  command(b, 7, DMC_FW_MODE_POSITION, 0, 1 << 22, 20 << 16);
  save("near_truncated", b, n - 1);
  save("near_mode_out_of_range", b, command(b, 7, DMC_FW_MODE_COUNT, 0, 1 << 22, 20 << 16));
  save("near_unknown_flag", b, command(b, 7, DMC_FW_MODE_POSITION, 0x80u, 1 << 22, 20 << 16));
  save("near_negative_gain", b, command(b, 7, DMC_FW_MODE_POSITION, 0, 1 << 22, -1));
  save("near_far_position", b, command(b, 7, DMC_FW_MODE_POSITION, 0, 100 << 24, 20 << 16));
  const dmc_fw_command wrong = {7, DMC_FW_MODE_POSITION, 0, 0, 0, 0, 0, 0};
  save("near_wrong_joint", b, dmc_fw_encode_command(&wrong, 1, b, sizeof b));
  const dmc_fw_state_frame s = {0, 7, DMC_FW_MODE_POSITION, 0, 0, 0, 1234, 1, 2, 3, 4};
  save("state", b, dmc_fw_encode_state(&s, b, sizeof b));
  return 0;
}

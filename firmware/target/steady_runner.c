/* Steady-state cost of one joint in one mode, for the instruction counter: the hip-pitch configuration of
 * vector_config.h, a command frame every 80 ticks (500 Hz) encoded here on the target (so encoding, CRC,
 * decoding and validation are all counted: conservative), small encoder and current-ADC motion, 20000
 * ticks. DMC_STEADY_MODE selects the mode and DMC_STEADY_FLAGS the command flags (friction compensation).
 * Prints "steady ok" if the joint stayed in that mode without a fault, the sizes of the state and
 * configuration structs on this target, then "ticks: 20000 joints: 1". */
#include <stdint.h>

#include "dmc_fw/protocol.h"
#include "semihost.h"
#include "vector_config.h"

#ifndef DMC_STEADY_MODE
#error "define DMC_STEADY_MODE"
#endif
#ifndef DMC_STEADY_FLAGS
#define DMC_STEADY_FLAGS 0
#endif

#define STEADY_TICKS 20000

static void write_dec(unsigned v) { /* no printf on the target */
  char b[12];
  int n = 11;
  b[n] = '\0';
  do {
    b[--n] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v && n > 0);
  semihost_write0(b + n);
}

int main(void) {
  const dmc_fw_config* c = &dmc_vector_config[0];
  static dmc_fw_state s;
  dmc_fw_outputs out = {0};
  dmc_fw_init(&s, c, 0, 0);
  uint16_t enc = 0;
  uint32_t x = 12345u;
  for (int k = 0; k < STEADY_TICKS; ++k) {
    if (k % 80 == 0) {
      const dmc_fw_command cmd = {(uint16_t)(k / 80 + 1), DMC_STEADY_MODE, DMC_STEADY_FLAGS, 1 << 20, 1 << 15, 20 << 16,
                                  50 << 16, 2 << 16};
      uint8_t b[DMC_FW_COMMAND_FRAME_SIZE];
      dmc_fw_encode_command(&cmd, c->joint_id, b, sizeof b);
      dmc_fw_receive(&s, c, b, sizeof b);
    }
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    enc = (uint16_t)(enc + (x & 7u) - 3u);
    const dmc_fw_inputs in = {(uint16_t)(2048u + (x >> 24) - 128u), 3277u, enc};
    dmc_fw_tick(&s, c, &in, &out);
  }
  semihost_write0(out.mode == DMC_STEADY_MODE && out.faults == 0u ? "steady ok\n" : "NOT STEADY\n");
  semihost_write0("sizes: state ");  /* what one joint costs in RAM on this target (check_target.sh) */
  write_dec((unsigned)sizeof(dmc_fw_state));
  semihost_write0(" config ");
  write_dec((unsigned)sizeof(dmc_fw_config));
  semihost_write0("\nticks: 20000 joints: 1\n");
  return 0;
}

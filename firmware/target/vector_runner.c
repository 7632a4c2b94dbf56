/* Bit-exactness vector runner: the same scenario on the host and on the Cortex-M targets (qemu), printed
 * word by word so that the two outputs can be compared byte for byte (check_target.sh).
 *
 * Four joint-controller instances (configs: vector_config.h) run DMC_VECTOR_TICKS ticks at 40 kHz. Inputs
 * come from one xorshift32 stream: current ADC around the offset with noise, a crude first-order "plant"
 * that follows the duty, over-current and ADC-rail bursts; bus-voltage ADC near 80 V with rare dips and
 * rarer spikes; the encoder advancing by small random steps around a per-frame velocity, with rare large
 * jumps. Every 80 ticks each joint (at its own phase) gets a command frame from dmc_fw_encode_command:
 * random valid modes, references and gains in range, half of them with gear-friction compensation (both
 * signs of the velocity, its linear band and its bound are each reached: a self-check), sometimes out of
 * range, sometimes corrupted (bit
 * flips, truncation, replay, wrong joint id, bad header with a valid CRC), sometimes missing (a silent
 * stretch per joint trips the watchdog), and sometimes with the clear-faults flag.
 *
 * Printed: every output word of every tick and joint, every receive result, every 80 ticks the state
 * frame bytes, and at the end per-joint coverage counters and `ticks: N joints: 4`.
 *
 * Integer-only and portable C11: only well-defined arithmetic (no right shift of negative values, no
 * out-of-range signed conversions), its own hex/decimal formatting, no printf on the target. Output goes
 * through runner_puts(): stdio on the host, semihosting SYS_WRITE0 on the target (DMC_FW_TARGET). */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "dmc_fw/joint_controller.h"
#include "dmc_fw/protocol.h"
#include "vector_config.h"

#ifdef DMC_FW_TARGET
#include "semihost.h"
static void runner_puts(const char* s) { semihost_write0(s); }
#else
#include <stdio.h>
static void runner_puts(const char* s) { fputs(s, stdout); }
#endif

#define DMC_VECTOR_TICKS 8000u
#define FRAME_PERIOD 80u

/* ---- output: line buffer flushed in blocks (one semihosting call per block) ------------------------- */

static char out_buf[2048];
static size_t out_len;

static void out_flush(void) {
  out_buf[out_len] = '\0';
  if (out_len) runner_puts(out_buf);
  out_len = 0;
}
static void out_ch(char c) {
  if (out_len + 1 >= sizeof out_buf) out_flush();
  out_buf[out_len++] = c;
}
static void out_str(const char* s) {
  while (*s) out_ch(*s++);
}
static void out_hex(uint32_t v, int digits) {
  static const char hex[] = "0123456789abcdef";
  for (int i = digits - 1; i >= 0; --i) out_ch(hex[(v >> (4 * i)) & 0xFu]);
}
static void out_dec(uint32_t v) {
  char tmp[11];
  int n = 0;
  do {
    tmp[n++] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v);
  while (n) out_ch(tmp[--n]);
}
static void out_kv(const char* key, uint32_t v, int digits) {
  out_ch(' ');
  out_str(key);
  out_ch('=');
  out_hex(v, digits);
}

/* ---- deterministic randomness ------------------------------------------------------------------------ */

static uint32_t rng_state = 0x2545F491u;
static uint32_t rnd(void) {
  uint32_t x = rng_state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return rng_state = x;
}
/* Uniform-ish integer in [lo, hi] (lo <= hi), in unsigned arithmetic so nothing can overflow. */
static int32_t rnd_range(int32_t lo, int32_t hi) {
  const uint32_t span = (uint32_t)hi - (uint32_t)lo;
  const uint32_t r = span == UINT32_MAX ? rnd() : rnd() % (span + 1u);
  const uint32_t u = (uint32_t)lo + r;
  /* back to int32 without an implementation-defined conversion */
  return u <= 0x7FFFFFFFu ? (int32_t)u : (int32_t)(u - 0x80000000u) + INT32_MIN;
}
static bool one_in(uint32_t n) { return rnd() % n == 0u; }
static int32_t clamp_i32(int64_t v) { return v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v; }

/* ---- scenario state ---------------------------------------------------------------------------------- */

typedef struct {
  dmc_fw_config cfg;
  dmc_fw_state st;
  uint16_t encoder;
  int32_t adc_zero;      /* true zero-current ADC reading (nominal + a per-joint error) */
  int32_t enc_velocity;  /* counts per tick, changed with each frame */
  int32_t plant_counts;  /* ADC counts of current produced by the "plant" */
  uint32_t rail_left;    /* ADC-rail burst ticks remaining */
  uint16_t rail_value;
  uint32_t oc_left;      /* over-current burst ticks remaining */
  int32_t oc_counts;
  uint32_t dip_left;     /* bus-voltage dip / spike ticks remaining */
  uint16_t dip_value;
  uint16_t seq;
  uint8_t mode;          /* mode the scenario commands */
  uint8_t last_frame[DMC_FW_COMMAND_FRAME_SIZE];
  bool have_last;
  uint32_t silent_from, silent_to; /* no frames in [from, to): the watchdog must trip */
  /* coverage */
  uint32_t mode_ticks[DMC_FW_MODE_COUNT + 1];
  uint32_t rx_count[DMC_FW_RX_OUT_OF_RANGE + 2];
  uint16_t faults_seen, limits_seen;
  uint32_t fc_ticks[3]; /* CURRENT_TORQUE with friction compensation: dq < -band, inside the band, dq > band */
} joint;

static joint joints[DMC_VECTOR_JOINTS];
static int failures;

static void fail(const char* what, unsigned j) {
  out_str("FAIL ");
  out_str(what);
  out_str(" joint ");
  out_dec(j);
  out_ch('\n');
  ++failures;
}

static uint16_t adc_clip(int32_t v) { return (uint16_t)(v < 0 ? 0 : v > 4095 ? 4095 : v); }

static void make_inputs(joint* J, const dmc_fw_outputs* prev, dmc_fw_inputs* in) {
  const int32_t offset = J->adc_zero;
  /* Plant: current follows duty with a first-order lag (C division truncates toward zero: portable). */
  const int32_t target = prev->pwm_enable ? (int32_t)prev->duty_q15 / 40 : 0;
  J->plant_counts += (target - J->plant_counts) / 4;
  int32_t adc = offset + J->plant_counts + rnd_range(-24, 24);
  if (J->oc_left == 0u && one_in(5000u)) {
    J->oc_left = (uint32_t)rnd_range(1, 8);
    J->oc_counts = rnd_range(1900, 2040) * (one_in(2u) ? 1 : -1);
  }
  if (J->oc_left) {
    --J->oc_left;
    adc = offset + J->oc_counts;
  }
  if (J->rail_left == 0u && one_in(3000u)) {
    J->rail_left = (uint32_t)rnd_range(1, 16);
    J->rail_value = one_in(2u) ? 0u : 4095u;
  }
  if (J->rail_left) {
    --J->rail_left;
    in->adc_current = J->rail_value;
  } else {
    in->adc_current = adc_clip(adc);
  }

  if (J->dip_left == 0u && one_in(6000u)) {
    J->dip_left = (uint32_t)rnd_range(1, 60);
    J->dip_value = one_in(5u) ? (uint16_t)rnd_range(3900, 4000) : (uint16_t)rnd_range(1200, 1700);
  }
  if (J->dip_left) {
    --J->dip_left;
    in->adc_vbus = (uint16_t)(J->dip_value + rnd_range(-8, 8));
  } else {
    in->adc_vbus = (uint16_t)rnd_range(3277 - 20, 3277 + 20);
  }

  int32_t step = J->enc_velocity + rnd_range(-2, 2);
  if (one_in(15000u)) step = rnd_range(1000, 6000) * (one_in(2u) ? 1 : -1);
  J->encoder = (uint16_t)(((uint32_t)J->encoder + (uint32_t)(step + 0x10000)) & 0xFFFFu); /* wraps mod 2^16 */
  in->encoder = J->encoder;
}

/* A random command: usually in range, sometimes out of it (rejected, or accepted and clamped). */
static void make_command(joint* J, uint32_t tick, dmc_fw_command* k) {
  const dmc_fw_config* c = &J->cfg;
  if (!J->have_last || one_in(4u)) { /* the commanded mode changes now and then */
    static const uint8_t modes[10] = {DMC_FW_MODE_OFF, DMC_FW_MODE_DAMP, DMC_FW_MODE_DAMP,
                                      DMC_FW_MODE_POSITION, DMC_FW_MODE_POSITION, DMC_FW_MODE_POSITION,
                                      DMC_FW_MODE_CURRENT_TORQUE, DMC_FW_MODE_CURRENT_TORQUE,
                                      DMC_FW_MODE_CURRENT_TORQUE, DMC_FW_MODE_BRAKE};
    J->mode = modes[rnd() % 10u];
  }
  J->seq = (uint16_t)((J->seq + 1u) & 0xFFFFu); /* wraps 0xFFFF -> 0 */
  k->seq = J->seq;
  k->mode = J->mode;
  k->flags = one_in(7u) ? DMC_FW_FLAG_CLEAR_FAULTS : 0u;
  if (tick >= J->silent_to && tick < J->silent_to + FRAME_PERIOD) k->flags = DMC_FW_FLAG_CLEAR_FAULTS;
  if (one_in(2u)) k->flags |= DMC_FW_FLAG_FRICTION_COMP; /* half the frames: the compensated law */
  /* references around the current angle, inside the joint range */
  const int32_t q = J->st.q_q24;
  const int32_t span = (int32_t)1 << 22; /* +-0.25 rad */
  int32_t lo = q - span < c->q_min_q24 ? c->q_min_q24 : q - span;
  int32_t hi = q + span > c->q_max_q24 ? c->q_max_q24 : q + span;
  if (lo > hi) lo = hi = c->q_min_q24;
  k->q_ref_q24 = rnd_range(lo, hi);
  k->dq_ref_q16 = rnd_range(-c->dq_max_q16 / 4, c->dq_max_q16 / 4);
  k->tau_ref_q16 = rnd_range(-c->torque_max_q16 / 2, c->torque_max_q16 / 2);
  k->kp_q16 = rnd_range(0, c->kp_max_q16 / 20);
  k->kd_q16 = rnd_range(0, c->kd_max_q16 / 20);
  switch (rnd() % 24u) {
    case 0: k->q_ref_q24 = clamp_i32((int64_t)c->q_max_q24 + c->q_margin_q24 + rnd_range(1, 1 << 20)); break;
    case 1: k->q_ref_q24 = clamp_i32((int64_t)c->q_min_q24 - rnd_range(0, c->q_margin_q24)); break;
    case 2: k->dq_ref_q16 = clamp_i32((int64_t)c->dq_max_q16 + rnd_range(0, c->dq_max_q16)); break;
    case 3: k->tau_ref_q16 = clamp_i32(-(int64_t)c->torque_max_q16 - rnd_range(0, c->torque_max_q16)); break;
    case 4: k->kp_q16 = clamp_i32((int64_t)c->kp_max_q16 + rnd_range(1, 1 << 20)); break;
    case 5: k->kd_q16 = -rnd_range(1, 1 << 16); break;
    case 6: k->mode = (uint8_t)rnd_range(DMC_FW_MODE_COUNT, 255); break;
    case 7: k->tau_ref_q16 = INT32_MAX; k->dq_ref_q16 = INT32_MIN; break;
    default: break;
  }
  /* the velocity the encoder follows until the next frame: small (|12| counts per tick is about 3 rad/s,
   * past the friction feed-forward's bound), sometimes reversed */
  J->enc_velocity = rnd_range(-12, 12);
}

static void deliver(joint* J, unsigned j, const uint8_t* frame, size_t len, char tag) {
  const dmc_fw_rx_result r = dmc_fw_receive(&J->st, &J->cfg, frame, len);
  const unsigned ri = (unsigned)r <= (unsigned)DMC_FW_RX_OUT_OF_RANGE ? (unsigned)r : DMC_FW_RX_OUT_OF_RANGE + 1u;
  ++J->rx_count[ri];
  out_str("R j=");
  out_dec(j);
  out_ch(' ');
  out_ch(tag);
  out_kv("len", (uint32_t)len, 2);
  out_kv("r", (uint32_t)r, 2);
  out_ch('\n');
}

static void frame_slot(joint* J, unsigned j, uint32_t tick) {
  if (tick >= J->silent_from && tick < J->silent_to) return;
  dmc_fw_command k;
  make_command(J, tick, &k);
  uint8_t f[DMC_FW_COMMAND_FRAME_SIZE + 4];
  if (dmc_fw_encode_command(&k, J->cfg.joint_id, f, DMC_FW_COMMAND_FRAME_SIZE - 1u) != 0u) fail("encode cap", j);
  if (dmc_fw_encode_command(&k, J->cfg.joint_id, f, sizeof f) != DMC_FW_COMMAND_FRAME_SIZE) fail("encode", j);
  uint8_t bad[sizeof f];
  for (size_t i = 0; i < sizeof f; ++i) bad[i] = f[i];
  bool send_good = true;
  switch (rnd() % 16u) {
    case 0: /* one flipped bit anywhere: header or CRC error */
      bad[rnd() % DMC_FW_COMMAND_FRAME_SIZE] ^= (uint8_t)(1u << (rnd() % 8u));
      deliver(J, j, bad, DMC_FW_COMMAND_FRAME_SIZE, 'b');
      send_good = !one_in(3u);
      break;
    case 1: /* truncated, or one byte too long */
      deliver(J, j, bad, one_in(4u) ? DMC_FW_COMMAND_FRAME_SIZE + 1u : (size_t)rnd_range(0, 29), 't');
      break;
    case 2: /* wrong joint */
      (void)dmc_fw_encode_command(&k, (uint8_t)(J->cfg.joint_id + 1u), bad, sizeof bad);
      deliver(J, j, bad, DMC_FW_COMMAND_FRAME_SIZE, 'w');
      send_good = !one_in(2u);
      break;
    case 3: /* wrong magic / version / type, with a valid CRC */
      bad[rnd() % 3u] ^= (uint8_t)rnd_range(1, 255);
      {
        const uint16_t crc = dmc_fw_crc16(bad, DMC_FW_COMMAND_FRAME_SIZE - 2u);
        bad[28] = (uint8_t)(crc & 0xFFu);
        bad[29] = (uint8_t)(crc >> 8);
      }
      deliver(J, j, bad, DMC_FW_COMMAND_FRAME_SIZE, 'h');
      break;
    case 4: /* frame dropped */
      send_good = false;
      break;
    default: break;
  }
  if (send_good) {
    deliver(J, j, f, DMC_FW_COMMAND_FRAME_SIZE, 'g');
    for (size_t i = 0; i < DMC_FW_COMMAND_FRAME_SIZE; ++i) J->last_frame[i] = f[i];
    J->have_last = true;
    if (one_in(8u)) deliver(J, j, f, DMC_FW_COMMAND_FRAME_SIZE, 'r'); /* immediate duplicate */
  } else if (J->have_last && one_in(2u)) {
    deliver(J, j, J->last_frame, DMC_FW_COMMAND_FRAME_SIZE, 'r'); /* replay of an older frame */
  }
}

static void print_state(joint* J, unsigned j) {
  uint8_t buf[DMC_FW_STATE_FRAME_SIZE + 4];
  if (dmc_fw_write_state(&J->st, &J->cfg, buf, DMC_FW_STATE_FRAME_SIZE - 1u) != 0u) fail("write_state cap", j);
  const size_t n = dmc_fw_write_state(&J->st, &J->cfg, buf, sizeof buf);
  if (n != DMC_FW_STATE_FRAME_SIZE) fail("write_state", j);
  dmc_fw_state_frame sf;
  if (dmc_fw_decode_state(buf, n, &sf) != DMC_FW_RX_OK || sf.joint_id != J->cfg.joint_id || sf.tick != J->st.tick ||
      sf.q_q24 != J->st.q_q24 || sf.faults != J->st.faults)
    fail("state frame round trip", j);
  out_str("S j=");
  out_dec(j);
  out_ch(' ');
  for (size_t i = 0; i < n; ++i) out_hex(buf[i], 2);
  out_kv("acc", J->st.rx.accepted, 4);
  out_ch('\n');
}

/* Which part of the friction law acted this tick (coverage: both signs and the linear band). */
static void count_friction_region(joint* J, const dmc_fw_outputs* o) {
  if (o->mode != DMC_FW_MODE_CURRENT_TORQUE || !(J->st.cmd.flags & DMC_FW_FLAG_FRICTION_COMP)) return;
  const int64_t x = (int64_t)J->st.dq_q16 * J->cfg.fc_inv_band_q16; /* dq / band in Q32 */
  ++J->fc_ticks[x < -((int64_t)1 << 32) ? 0 : x > ((int64_t)1 << 32) ? 2 : 1];
}

static void print_outputs(uint32_t tick, unsigned j, const dmc_fw_outputs* o) {
  out_hex(tick, 4);
  out_ch(' ');
  out_dec(j);
  out_kv("d", (uint16_t)o->duty_q15, 4);
  out_kv("e", o->pwm_enable, 1);
  out_kv("m", o->mode, 1);
  out_kv("v", (uint32_t)o->v_cmd_q16, 8);
  out_kv("i", (uint32_t)o->i_ref_q16, 8);
  out_kv("l", o->limits, 4);
  out_kv("f", o->faults, 4);
  out_ch('\n');
}

/* The four scenario joints: configuration, initial counter and angle, ADC zero error, silent stretch. */
static void init_joints(dmc_fw_outputs* prev) {
  for (unsigned j = 0; j < DMC_VECTOR_JOINTS; ++j) {
    joint* J = &joints[j];
    J->cfg = dmc_vector_config[j];
    J->encoder = dmc_vector_encoder_init[j];
    /* ADC zero errors: three inside the calibration tolerance, one outside (calibration fault) */
    J->adc_zero = J->cfg.adc_offset_nominal + (j == 3u ? J->cfg.adc_offset_tolerance + 30 : 30 * (int32_t)j - 45);
    J->seq = (uint16_t)(0xFFC0u + 7u * j); /* the sequence number wraps during the run */
    J->silent_from = 2000u + 1500u * j;
    J->silent_to = J->silent_from + J->cfg.watchdog_ticks + 2u * FRAME_PERIOD;
    const dmc_fw_config_error chk = dmc_fw_config_check(&J->cfg);
    dmc_fw_init(&J->st, &J->cfg, J->encoder, dmc_vector_q_init_q24[j]);
    out_str("C j=");
    out_dec(j);
    out_kv("id", J->cfg.joint_id, 2);
    out_kv("check", (uint32_t)chk, 8);
    out_kv("q0", (uint32_t)J->st.q_q24, 8);
    out_kv("f", J->st.faults, 4);
    out_ch('\n');
    if (chk != DMC_FW_CONFIG_OK) fail("config_check", j);
    prev[j].duty_q15 = 0;
    prev[j].pwm_enable = 0;
  }
}

/* One instance with a broken configuration: it must come up faulted and braking, for the right reason. */
static void run_broken_instance(void) {
  dmc_fw_config broken = dmc_vector_config[0];
  broken.duty_max_q15 = 0;
  dmc_fw_state st;
  dmc_fw_init(&st, &broken, 0u, 0);
  dmc_fw_inputs in = {2048u, 3277u, 0u};
  dmc_fw_outputs o;
  dmc_fw_tick(&st, &broken, &in, &o);
  const dmc_fw_config_error e = dmc_fw_config_check(&broken);
  if (e != DMC_FW_CONFIG_DUTY_MAX) fail("config_check reason", 9u);
  out_str("B");
  out_kv("check", (uint32_t)e, 2);
  out_ch('\n');
  out_str("B");
  print_outputs(0u, 9u, &o);
}

/* One tick of one joint: its frame slot, inputs, the controller, the printed outputs and coverage. */
static void tick_joint(joint* J, unsigned j, uint32_t tick, dmc_fw_outputs* prev) {
  if (tick % FRAME_PERIOD == (7u + 20u * j) % FRAME_PERIOD) frame_slot(J, j, tick);
  dmc_fw_inputs in;
  make_inputs(J, prev, &in);
  dmc_fw_tick(&J->st, &J->cfg, &in, prev);
  print_outputs(tick, j, prev);
  ++J->mode_ticks[prev->mode < DMC_FW_MODE_COUNT ? prev->mode : DMC_FW_MODE_COUNT];
  J->faults_seen |= prev->faults;
  count_friction_region(J, prev);
  J->limits_seen |= prev->limits;
  if (tick % FRAME_PERIOD == FRAME_PERIOD - 1u) print_state(J, j);
}

static void out_counts(const char* label, const uint32_t* n, unsigned count) {
  out_str(label);
  for (unsigned i = 0; i < count; ++i) {
    out_ch(' ');
    out_dec(n[i]);
  }
}

/* Per-joint coverage lines, and the self-check that the friction path was really exercised: both signs,
 * the linear band and the bound. */
static void print_coverage(void) {
  uint32_t fc_all[3] = {0u, 0u, 0u};
  bool fc_limit_seen = false;
  for (unsigned j = 0; j < DMC_VECTOR_JOINTS; ++j) {
    const joint* J = &joints[j];
    out_str("coverage j=");
    out_dec(j);
    out_counts(" modes", J->mode_ticks, DMC_FW_MODE_COUNT + 1u);
    out_counts(" rx", J->rx_count, DMC_FW_RX_OUT_OF_RANGE + 2u);
    out_kv("faults_seen", J->faults_seen, 4);
    out_kv("limits_seen", J->limits_seen, 4);
    out_counts(" friction_comp", J->fc_ticks, 3u);
    out_ch('\n');
    for (unsigned r = 0; r < 3u; ++r) fc_all[r] += J->fc_ticks[r];
    fc_limit_seen |= (J->limits_seen & DMC_FW_LIMIT_FRICTION_COMP) != 0u;
  }
  if (fc_all[0] == 0u || fc_all[1] == 0u || fc_all[2] == 0u) fail("friction compensation region coverage", 0u);
  if (!fc_limit_seen) fail("friction compensation bound never reached", 0u);
}

int main(void) {
  dmc_fw_outputs prev[DMC_VECTOR_JOINTS];
  out_str("dmc_fw vector runner\n");
  init_joints(prev);
  run_broken_instance();
  for (uint32_t tick = 0; tick < DMC_VECTOR_TICKS; ++tick)
    for (unsigned j = 0; j < DMC_VECTOR_JOINTS; ++j) tick_joint(&joints[j], j, tick, &prev[j]);
  print_coverage();
  out_str("ticks: ");
  out_dec(DMC_VECTOR_TICKS);
  out_str(" joints: ");
  out_dec(DMC_VECTOR_JOINTS);
  out_ch('\n');
  if (failures) out_str("vector runner: FAILED self-checks\n");
  out_flush();
  return failures ? 1 : 0;
}

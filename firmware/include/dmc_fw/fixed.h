/* Fixed-point arithmetic shared by every firmware block.
 *
 * Q formats (value = integer / 2^frac):
 *   angle         int32  Q8.24   rad        (+-128 rad, 6.0e-8 rad)
 *   rate          int32  Q16.16  rad/s      (+-32768 rad/s, 1.5e-5 rad/s)
 *   current       int32  Q16.16  A
 *   torque        int32  Q16.16  Nm
 *   voltage       int32  Q16.16  V
 *   gains         int32  Q16.16  (A/rad, A/(rad/s), V/A, A/Nm, ...)
 *   filter coeff  int32  Q2.30   (dimensionless, 0..1)
 *   duty          int16  Q1.15   (-1 .. 1-2^-15, fraction of the bus voltage)
 *
 * Rounding rule: every right shift that drops bits rounds to nearest, ties toward +infinity
 * (add 2^(n-1), then floor). Right shifts of negative values are implementation-defined in C; GCC and
 * Clang (host and arm-none-eabi) define them as arithmetic shifts, i.e. floor division by 2^n. That is
 * asserted at compile time below, so a compiler that did otherwise fails to build instead of silently
 * computing different words than the host.
 * Overflow rule: nothing wraps. Every narrowing saturates and reports that it did.
 */
#ifndef DMC_FW_FIXED_H
#define DMC_FW_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#define DMC_FW_Q24 24
#define DMC_FW_Q16 16
#define DMC_FW_Q30 30
#define DMC_FW_Q15 15
#define DMC_FW_ONE_Q16 ((int32_t)1 << 16)
#define DMC_FW_ONE_Q30 ((int32_t)1 << 30)

#ifdef __cplusplus
#define DMC_FW_STATIC_ASSERT static_assert
#else
#define DMC_FW_STATIC_ASSERT _Static_assert
#endif
DMC_FW_STATIC_ASSERT((-1 >> 1) == -1 && ((int64_t)-3 >> 1) == -2 && ((int32_t)-5 >> 2) == -2,
               "dmc_fw requires arithmetic right shifts of negative values (floor division by 2^n)");

/* floor(x / 2^n) for 0 <= n < 63. */
static inline int64_t dmc_fw_floor_shift(int64_t x, unsigned n) { return x >> n; }

/* round(x / 2^n), ties toward +infinity; n >= 1. x must be below INT64_MAX - 2^(n-1). */
static inline int64_t dmc_fw_round_shift(int64_t x, unsigned n) {
  return dmc_fw_floor_shift(x + ((int64_t)1 << (n - 1)), n);
}

/* Saturate a 64-bit value into int32; *sat |= true when it had to. */
static inline int32_t dmc_fw_sat32(int64_t x, bool* sat) {
  /* x fits iff x + 2^31 lies in [0, 2^32): one 64-bit add and a test of the high word. */
  if (((uint64_t)x + 0x80000000u) >> 32) {
    *sat = true;
    return x > 0 ? INT32_MAX : INT32_MIN;
  }
  return (int32_t)x;
}

/* a * b with the product shifted right by n (rounded), saturated to int32. */
static inline int32_t dmc_fw_mul(int32_t a, int32_t b, unsigned n, bool* sat) {
  return dmc_fw_sat32(dmc_fw_round_shift((int64_t)a * (int64_t)b, n), sat);
}

/* a + b saturated. */
static inline int32_t dmc_fw_add(int32_t a, int32_t b, bool* sat) {
  return dmc_fw_sat32((int64_t)a + (int64_t)b, sat);
}

/* Clamp x into [lo, hi]; *hit |= true when it had to. */
static inline int32_t dmc_fw_clamp(int32_t x, int32_t lo, int32_t hi, bool* hit) {
  if (x > hi) { *hit = true; return hi; }
  if (x < lo) { *hit = true; return lo; }
  return x;
}

static inline int32_t dmc_fw_abs32(int32_t x) { return x == INT32_MIN ? INT32_MAX : (x < 0 ? -x : x); }

#endif /* DMC_FW_FIXED_H */

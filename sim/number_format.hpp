// The log's number format, printf's "%.9g", at a fraction of std::to_chars' cost.
//
// Why: a 500 Hz log row holds 250 to 370 numbers, and std::to_chars(general, 9) takes about 70 ns each
// here -- a twentieth of the co-simulation's step. Most logged values are angles, rates, forces and
// positions between 1e-4 and 1e9, which print in %g's fixed notation; for those the nine significant
// digits come from one multiplication by an exact power of ten and one rounding to an integer.
//
// Exactness: 10^k is exact in a double for k <= 22, so the scaled value a * 10^k (or a / 10^-k) carries
// at most half an ulp of error -- below 1.2e-7 for values under 2^31. Its rounding to an integer is
// therefore the correct rounding of the exact decimal value unless its fraction lies within 1e-6 of one
// half; those near-ties, values outside the fixed range and non-finite values take std::to_chars
// (test NumberFormat.MatchesPrintfOnMillionsOfValues holds the result to snprintf's, character for
// character).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>

namespace dmc::sim {

namespace detail {
inline double exactPow10(int k) {  // 10^k for 0 <= k <= 22, exact
  static const double table[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  return table[k];
}

/// The nine significant digits of a (> 0) with decimal exponent x, or false where the fast path cannot
/// guarantee printf's result (outside %g's fixed range, or a near-tie).
inline bool nineDigits(double a, int& x, std::int64_t& digits) {
  if (!(a >= 1e-4 && a < 1e9)) return false;
  // An estimate of the decimal exponent, 10^x <= a < 10^(x+1); rounding in a * 10^-x near a power of ten
  // can leave it one off, which the scaled value below shows and corrects.
  x = a >= 1.0 ? 0 : -1;
  if (a >= 1.0) {
    while (x < 8 && a >= exactPow10(x + 1)) ++x;
  } else {
    while (x > -4 && a * exactPow10(-x) < 1.0) --x;
  }
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int k = 8 - x;  // digits = a * 10^k, in [1e8, 1e9) when x is right
    const double scaled = k >= 0 ? a * exactPow10(k) : a / exactPow10(-k);
    if (scaled < 1e8) { --x; continue; }
    if (scaled >= 1e9) { ++x; continue; }
    // scaled > 0: truncation is the floor, without the libm call std::floor is on baseline x86-64.
    const double whole = static_cast<double>(static_cast<std::int64_t>(scaled)), fraction = scaled - whole;
    if (std::abs(fraction - 0.5) < 1e-6) return false;  // a near-tie: the exact decimal value decides
    digits = static_cast<std::int64_t>(fraction > 0.5 ? whole + 1.0 : whole);
    if (digits == 1000000000) {  // rounds up to 10^(x+1)
      ++x;
      digits = 100000000;
    }
    return x >= -4 && x < 9;  // %g's fixed range, on the rounded value's exponent
  }
  return false;
}
}  // namespace detail

/// Writes v as printf("%.9g", v) would (the "C" locale) into [p, end) (at least 32 characters); returns
/// the end of what it wrote.
inline char* formatG9(char* p, char* end, double v) {
  if (v == 0.0) {  // the commonest value of a log row (idle joints, contacts off): "0" or "-0"
    if (std::signbit(v)) *p++ = '-';
    *p++ = '0';
    return p;
  }
  int x = 0;
  std::int64_t digits = 0;
  if (!detail::nineDigits(std::abs(v), x, digits)) return std::to_chars(p, end, v, std::chars_format::general, 9).ptr;
  char d[9];
  for (int i = 8; i >= 0; --i, digits /= 10) d[i] = static_cast<char>('0' + digits % 10);
  int last = 8;  // %g drops trailing zeros of the fraction (and the point with them)
  if (v < 0) *p++ = '-';
  if (x >= 0) {
    while (last > x && d[last] == '0') --last;
    for (int i = 0; i <= x; ++i) *p++ = d[i];
    if (last > x) {
      *p++ = '.';
      for (int i = x + 1; i <= last; ++i) *p++ = d[i];
    }
  } else {
    while (d[last] == '0') --last;  // d[0] is not '0': the loop stops
    *p++ = '0';
    *p++ = '.';
    for (int i = -1; i > x; --i) *p++ = '0';
    for (int i = 0; i <= last; ++i) *p++ = d[i];
  }
  return p;
}

}  // namespace dmc::sim

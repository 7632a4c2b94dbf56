// The log's number format, printf's "%.9g", at a fraction of std::to_chars' cost.
//
// Why: a 500 Hz log row holds 250 to 370 numbers, and std::to_chars(general, 9) takes about 70 ns each
// here -- a twentieth of the co-simulation's step. For a value between 2^-46 (1.4e-14) and 1e31
// (angles, rates, forces, positions, and the small residues of a robot at rest: a ninth of a
// torque-controlled row is below 1e-4) the nine significant digits come from one multiplication or
// division by an exact power of ten and one rounding to an integer; %g prints them in fixed notation for
// decimal exponents -4 to 8 and in exponential notation ("1.5e-05") outside.
//
// Exactness: 10^k is exact in a double for k <= 22, so the scaled value a * 10^k (or a / 10^-k), in
// [1e8, 1e9), carries at most half an ulp of error -- below 6e-8. Its rounding to an integer is
// therefore the correct rounding of the exact decimal value unless its fraction lies within 1e-6 of one
// half; those near-ties, values outside the range and non-finite values take std::to_chars (test
// NumberFormat.MatchesPrintfOnMillionsOfValues holds the result to snprintf's, character for character).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dmc::sim {

namespace detail {
inline double exactPow10(int k) {  // 10^k for 0 <= k <= 22, exact
  static const double table[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  return table[k];
}

/// The nine significant digits of a (> 0) and their decimal exponent x (a = digits 10^(x - 8), rounded),
/// or false where the fast path cannot guarantee printf's result (outside [2^-46, 1e31): there 10^(8 - x)
/// is no longer exact; or a near-tie).
inline bool nineDigits(double a, int& x, std::int64_t& digits) {
  // The decimal exponent from the binary one: floor(e2 log10 2) is x or x - 1, and the scaled value below
  // shows which and corrects it. The range is the exact powers' (|8 - x| <= 22), which also turns away
  // subnormals, infinities and NaN (their e2 is -1023 or 1024).
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>((bits >> 52) & 0x7FF) - 1023;
  x = (e2 * 78913) >> 18;  // floor(e2 log10 2) for |e2| < 2^12 (78913 / 2^18 = 0.301029...)
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int k = 8 - x;  // digits = a * 10^k, in [1e8, 1e9) when x is right
    if (k > 22 || k < -22) return false;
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
    return true;
  }
  return false;
}

/// The nine decimal digits of n (< 10^9) into d[0..8], most significant first: two at a time from a
/// table, in 32-bit arithmetic (four divisions by a constant instead of nine, each a multiply).
inline void nineDigitChars(std::uint32_t n, char* d) {
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  for (int i = 7; i >= 1; i -= 2, n /= 100) {
    const std::uint32_t r = 2 * (n % 100);
    d[i] = kPairs[r];
    d[i + 1] = kPairs[r + 1];
  }
  d[0] = static_cast<char>('0' + n);
}

/// The nine digits d[0..8] with %g's trailing zeros dropped: the index of the last one kept, at least
/// `keep` (the digits before the decimal point stay).
inline int lastSignificant(const char* d, int keep) {
  int last = 8;
  while (last > keep && d[last] == '0') --last;
  return last;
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
  detail::nineDigitChars(static_cast<std::uint32_t>(digits), d);
  if (v < 0) *p++ = '-';
  // %g's fixed notation for exponents -4 to 8; outside, one digit before the point and an exponent.
  const bool exponential = x >= 9 || x < -4;
  const int point = exponential ? 0 : x;  // digits before the point, less one
  if (point >= 0) {
    const int last = detail::lastSignificant(d, point);
    for (int i = 0; i <= point; ++i) *p++ = d[i];
    if (last > point) {
      *p++ = '.';
      for (int i = point + 1; i <= last; ++i) *p++ = d[i];
    }
  } else {
    const int last = detail::lastSignificant(d, 0);  // d[0] is not '0'
    *p++ = '0';
    *p++ = '.';
    for (int i = -1; i > x; --i) *p++ = '0';
    for (int i = 0; i <= last; ++i) *p++ = d[i];
  }
  if (exponential) {  // e+XX: two digits, |x| <= 31 here (30, rounded up)
    const int e = x < 0 ? -x : x;
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    *p++ = static_cast<char>('0' + e / 10);
    *p++ = static_cast<char>('0' + e % 10);
  }
  return p;
}

}  // namespace dmc::sim

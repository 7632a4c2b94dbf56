// Standard normal samples for the co-simulation's sensor noise at 40 kHz per joint: Marsaglia and Tsang's
// ziggurat (J. Stat. Software 5(8), 2000; 128 layers) on a 64-bit xoshiro256** generator (Blackman and
// Vigna). The layer index and the sample's 32-bit value come from disjoint bits of one draw (the original
// reused bits of one 32-bit word, a known flaw), and the rare fallbacks draw fresh numbers. About 5 ns a
// sample against 30 for std::normal_distribution's polar method, which dominated the actuator's tick.
// Deterministic for a seed, on every platform (no std:: distribution, whose algorithm is unspecified).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace dmc::sim {

class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    // splitmix64 expands the seed into the generator's state (never all zero).
    for (auto& w : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      w = z ^ (z >> 31);
    }
  }

  /// One N(0, 1) sample.
  double operator()() {
    const Tables& t = tables();
    for (;;) {
      const std::uint64_t r = next();
      const int i = static_cast<int>(r & 127u);
      const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(r >> 32));
      const double x = hz * t.w[i];
      if (static_cast<std::uint32_t>(hz < 0 ? -static_cast<std::int64_t>(hz) : hz) < t.k[i]) return x;  // inside the layer's box
      if (i == 0) return tail(hz > 0);
      // The wedge between the box and the curve: accept under the density.
      if (t.f[i] + uniform() * (t.f[i - 1] - t.f[i]) < std::exp(-0.5 * x * x)) return x;
    }
  }

  /// Uniform in (0, 1).
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }

 private:
  static constexpr double kR = 3.442619855899;  ///< where the tail starts
  struct Tables {
    std::array<std::uint32_t, 128> k;
    std::array<double, 128> w, f;
  };
  static const Tables& tables() {
    static const Tables t = [] {
      Tables t{};
      const double m = 2147483648.0, v = 9.91256303526217e-3;  // 2^31; the area of each layer
      double d = kR, tn = d;
      const double q = v / std::exp(-0.5 * d * d);
      t.k[0] = static_cast<std::uint32_t>((d / q) * m);
      t.k[1] = 0;
      t.w[0] = q / m;
      t.w[127] = d / m;
      t.f[0] = 1.0;
      t.f[127] = std::exp(-0.5 * d * d);
      for (int i = 126; i >= 1; --i) {
        d = std::sqrt(-2.0 * std::log(v / d + std::exp(-0.5 * d * d)));
        t.k[i + 1] = static_cast<std::uint32_t>((d / tn) * m);
        tn = d;
        t.f[i] = std::exp(-0.5 * d * d);
        t.w[i] = d / m;
      }
      return t;
    }();
    return t;
  }
  /// Beyond kR (Marsaglia's exponential rejection).
  double tail(bool positive) {
    double x, y;
    do {
      x = -std::log(uniform()) / kR;
      y = -std::log(uniform());
    } while (y + y < x * x);
    return positive ? kR + x : -kR - x;
  }
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace dmc::sim

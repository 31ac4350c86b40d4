#pragma once
/// \file
/// The one random number generator of vigil: xoshiro256** seeded through SplitMix64, with the
/// uniform, normal and exponential transforms written here (not <random>'s distributions, whose
/// algorithms are implementation-defined), so that a seed gives the same numbers with any standard
/// library. Independent streams for independent uses (entry angles, measurement noise, random
/// manoeuvres) come from `Rng(seed, stream)`: changing how many numbers one use draws does not
/// change the others.

#include <cmath>
#include <cstdint>

namespace vigil {

class Rng {
 public:
  /// The generator for `seed` and stream number `stream` (any values).
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t z = seed ^ (0x9E3779B97F4A7C15ull * (stream + 1));
    for (auto& s : s_) s = splitmix(z);
  }

  /// 64 uniformly distributed bits.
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
  /// Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform on [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal (Box–Muller; one draw of two uniforms per call, the second value discarded
  /// so that every call consumes the same amount of the stream).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// Exponential with the given mean (> 0).
  double exponential(double mean) { return -mean * std::log(1.0 - uniform()); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix(std::uint64_t& z) {
    std::uint64_t r = (z += 0x9E3779B97F4A7C15ull);
    r = (r ^ (r >> 30)) * 0xBF58476D1CE4E5B9ull;
    r = (r ^ (r >> 27)) * 0x94D049BB133111EBull;
    return r ^ (r >> 31);
  }
  std::uint64_t s_[4];
};

/// Stream numbers of the mission's independent random uses.
namespace streams {
inline constexpr std::uint64_t kEntryAngles = 1;
inline constexpr std::uint64_t kMeasurementNoise = 2;
inline constexpr std::uint64_t kTargetManoeuvres = 3;
/// A campaign's per-seed variation of the scenario (mission::vary).
inline constexpr std::uint64_t kVariations = 4;
}  // namespace streams

}  // namespace vigil

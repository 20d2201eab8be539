#pragma once
/// Deterministic random numbers: every randomised component takes an explicit seed.
#include <cstdint>
#include <random>

namespace gtamp {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  /// Uniform integer in [0, n).
  std::size_t index(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(engine_); }
  /// A fresh seed for a sub-computation, derived deterministically.
  std::uint64_t fork() { return engine_(); }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

/// Mixes a base seed with a salt (e.g. an object index) into an independent seed.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t salt);

}  // namespace gtamp

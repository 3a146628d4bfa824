#pragma once
/// A small seeded random generator (xoshiro256**, seeded by splitmix64) whose draws are identical
/// on every compiler and standard library, unlike std:: distributions.
#include <cstdint>

namespace fhdrl {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0.
  std::uint64_t uniform_int(std::uint64_t n);
  /// Standard normal (Box-Muller; deterministic).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// An independent generator derived from this one's seed and a stream id.
  static Rng derive(std::uint64_t seed, std::uint64_t stream);

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace fhdrl

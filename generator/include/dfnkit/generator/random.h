#pragma once
/// \file random.h
/// The generator's random numbers: a portable 64-bit generator (xoshiro256**, seeded through
/// SplitMix64) and uniform doubles made from its bits. The standard library's engines are
/// portable but its distributions are not (each library samples them its own way), so the
/// generator samples every distribution itself from these uniforms, by inverse CDF.

#include <cstdint>

namespace dfn::generator {

/// One stream of pseudo-random numbers; the same seed gives the same sequence everywhere.
class RandomStream {
 public:
  /// The stream of `seed`, sub-stream `stream` (the generator gives each family its own, so
  /// that a family's candidates do not depend on how many the families before it drew).
  explicit RandomStream(std::uint64_t seed, std::uint64_t stream = 0);

  /// The next 64 random bits.
  std::uint64_t next();
  /// Uniform in the open interval (0, 1): 53 random bits, centred in their cell, so that
  /// log(u) and log(1 - u) are always finite.
  double uniform_open();
  /// Uniform in [lo, hi] (lo + (hi - lo) u, u in (0, 1)).
  double uniform(double lo, double hi);

 private:
  std::uint64_t s_[4];
};

}  // namespace dfn::generator

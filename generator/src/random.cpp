// xoshiro256** (Blackman and Vigna, 2018), seeded with SplitMix64 as its authors advise.
#include "dfnkit/generator/random.h"

namespace dfn::generator {

namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream) {
  // Mixing the stream number through its own SplitMix64 step keeps neighbouring streams of one
  // seed unrelated.
  std::uint64_t mix = stream;
  std::uint64_t state = seed ^ splitmix64(mix);
  for (std::uint64_t& word : s_) word = splitmix64(state);
}

std::uint64_t RandomStream::next() {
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

double RandomStream::uniform_open() {
  constexpr double kUlp = 1.0 / 9007199254740992.0;  // 2^-53
  return (double(next() >> 11) + 0.5) * kUlp;
}

double RandomStream::uniform(double lo, double hi) { return lo + (hi - lo) * uniform_open(); }

}  // namespace dfn::generator

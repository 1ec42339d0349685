#pragma once
/// \file sign.h
/// Results of exact predicates: signs and named enums, never a bool behind an epsilon.

#include <cstdint>

namespace dfn::kernel {

/// Sign of an exactly evaluated expression.
enum class Sign : std::int8_t { Negative = -1, Zero = 0, Positive = 1 };

/// Side of an oriented plane. Above is the side its normal points to.
enum class Side : std::int8_t { Below = -1, On = 0, Above = 1 };

/// Result of an exact comparison of two quantities a and b.
enum class Comparison : std::int8_t { Smaller = -1, Equal = 0, Larger = 1 };

constexpr Side to_side(Sign s) { return static_cast<Side>(static_cast<std::int8_t>(s)); }
constexpr Sign opposite(Sign s) { return static_cast<Sign>(-static_cast<std::int8_t>(s)); }
constexpr Side opposite(Side s) { return static_cast<Side>(-static_cast<std::int8_t>(s)); }
constexpr Sign operator*(Sign a, Sign b) {
  return static_cast<Sign>(static_cast<std::int8_t>(a) * static_cast<std::int8_t>(b));
}
constexpr int to_int(Sign s) { return static_cast<int>(s); }
constexpr int to_int(Side s) { return static_cast<int>(s); }

const char* to_string(Sign s);
const char* to_string(Side s);
const char* to_string(Comparison c);

}  // namespace dfn::kernel

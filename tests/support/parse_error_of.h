#pragma once
// The ParseError that a call throws, if any: the reader tests look at its message and where.

#include <optional>

#include "dfnkit/io/parse_error.h"

namespace dfn::test_io {

template <class F>
std::optional<io::ParseError> parse_error_of(F&& f) {
  try {
    f();
  } catch (const io::ParseError& e) {
    return e;
  }
  return std::nullopt;
}

}  // namespace dfn::test_io

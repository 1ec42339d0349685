#pragma once
/// \file error.h
/// One exception hierarchy for the whole library. Bad input is an exception at the boundary
/// (a reader or an API entry) that says what is wrong and where; a broken internal invariant
/// is an AssertionError (see check.h). Library code never calls abort or exit.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace dfn::kernel {

/// Base of every exception thrown by dfnkit.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant: a bug in dfnkit, never the user's fault.
class AssertionError : public Error {
 public:
  using Error::Error;
};

/// Input that cannot be used as given. `what()` is one line a user can act on.
class InputError : public Error {
 public:
  using Error::Error;
};

/// Why a fracture polygon was rejected.
enum class PolygonDefect {
  TooFewCorners,    ///< fewer than three corners
  NonFiniteCorner,  ///< a coordinate is NaN or infinite
  RepeatedCorner,   ///< two consecutive corners are equal (a zero-length edge)
  CollinearCorners, ///< three consecutive corners on one line (exactly)
  Degenerate,       ///< all corners on one line: no plane
  NotPlanar,        ///< a corner is farther from the canonical plane than the tolerance
  NotConvex,        ///< a corner lies on the wrong side of an edge, in the polygon's plane
};

const char* to_string(PolygonDefect d);

/// A fracture polygon that failed validation. `corner()` is the 0-based corner the message
/// names (or -1), `value()` the offending measure (a distance for NotPlanar, else 0).
/// Readers catch it and rethrow as an InputError naming their file, line and fracture.
class PolygonError : public InputError {
 public:
  PolygonError(PolygonDefect defect, int corner, double value, const std::string& message)
      : InputError(message), defect_(defect), corner_(corner), value_(value) {}
  PolygonDefect defect() const { return defect_; }
  int corner() const { return corner_; }
  double value() const { return value_; }

 private:
  PolygonDefect defect_;
  int corner_;
  double value_;
};

}  // namespace dfn::kernel

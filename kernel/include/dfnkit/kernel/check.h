#pragma once
/// \file check.h
/// Checks that throw (CGAL's precondition/assertion style). They are compiled in when
/// DFNKIT_CHECKS is defined (Debug builds, tests, fuzzing) and vanish otherwise.
/// Preconditions on public API arguments that users can get wrong are not written with
/// these macros: those throw InputError unconditionally.

#include "dfnkit/kernel/error.h"

namespace dfn::kernel::detail {
[[noreturn]] void fail_check(const char* kind, const char* expr, const char* file, int line,
                             const char* msg);
}  // namespace dfn::kernel::detail

#if defined(DFNKIT_CHECKS)
#define DFN_CHECK_IMPL(kind, cond, msg) \
  ((cond) ? (void)0 : ::dfn::kernel::detail::fail_check(kind, #cond, __FILE__, __LINE__, msg))
#else
#define DFN_CHECK_IMPL(kind, cond, msg) ((void)0)
#endif

/// A condition the caller must meet.
#define DFN_PRECONDITION(cond, msg) DFN_CHECK_IMPL("precondition", cond, msg)
/// An invariant of the implementation.
#define DFN_ASSERT(cond, msg) DFN_CHECK_IMPL("assertion", cond, msg)

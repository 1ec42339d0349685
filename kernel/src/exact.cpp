#include "dfnkit/kernel/exact.h"

#include <gmp.h>
#include <mpfr.h>

namespace dfn::kernel {

namespace {
// Epeck's exact rational depends on how CGAL was configured (gmpxx, boost::multiprecision,
// or CGAL::Gmpq); each exposes its mpq_t differently.
template <class Q>
auto mpq_of(const Q& q, int) -> decltype(q.get_mpq_t()) { return q.get_mpq_t(); }  // mpq_class
template <class Q>
auto mpq_of(const Q& q, long) -> decltype(q.backend().data()) { return q.backend().data(); }
template <class Q>
auto mpq_of(const Q& q, ...) -> decltype(q.mpq()) { return q.mpq(); }  // CGAL::Gmpq
}  // namespace

double round_to_nearest(const ExactNumber& v) {
  const auto& q = CGAL::exact(v);  // boost::multiprecision gmp_rational
  mpfr_t x;
  mpfr_init2(x, 53);
  // mpfr_set_q rounds the rational once, to nearest, into 53 bits; get_d is then exact
  // except for overflow (to infinity) and subnormals, where MPFR rounds to nearest again
  // from the 53-bit value. Subnormal results are far below any mesh coordinate we take.
  mpfr_set_q(x, mpq_of(q, 0), MPFR_RNDN);
  const double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  return d;
}

Point3 round_to_nearest(const ExactPoint3& p) {
  return {round_to_nearest(p.x()), round_to_nearest(p.y()), round_to_nearest(p.z())};
}

}  // namespace dfn::kernel

#include "dfnkit/kernel/exact.h"

#include <cmath>
#include <limits>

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

// Round-to-nearest-even of a rational whose magnitude is below DBL_MIN: the nearest multiple
// of 2^-1074 (the subnormal spacing), computed with integers, so there is one rounding only.
double round_subnormal(mpq_srcptr q) {
  mpz_t l, m, rem;
  mpz_inits(l, m, rem, nullptr);
  mpz_abs(l, mpq_numref(q));
  mpz_mul_2exp(l, l, 1074);
  mpz_fdiv_qr(m, rem, l, mpq_denref(q));
  mpz_mul_2exp(rem, rem, 1);
  const int c = mpz_cmp(rem, mpq_denref(q));
  if (c > 0 || (c == 0 && mpz_odd_p(m))) mpz_add_ui(m, m, 1);
  const double mag = std::ldexp(mpz_get_d(m), -1074);  // m <= 2^52: both steps exact
  mpz_clears(l, m, rem, nullptr);
  return mpq_sgn(q) < 0 ? -mag : mag;
}

}  // namespace

double round_to_nearest(const ExactNumber& v) {
  const auto& q = CGAL::exact(v);
  mpfr_t x;
  mpfr_init2(x, 53);
  // mpfr_set_q rounds the rational once, to nearest, into 53 bits; mpfr_get_d is then exact
  // unless the result overflows (to infinity, as IEEE rounding does beyond DBL_MAX + ulp/2)
  // or is subnormal. A subnormal would be rounded a second time, from the 53-bit value, so
  // it is recomputed with integers instead.
  mpfr_set_q(x, mpq_of(q, 0), MPFR_RNDN);
  double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  if (std::fabs(d) < std::numeric_limits<double>::min()) d = round_subnormal(mpq_of(q, 0));
  return d;
}

Point3 round_to_nearest(const ExactPoint3& p) {
  return {round_to_nearest(p.x()), round_to_nearest(p.y()), round_to_nearest(p.z())};
}

}  // namespace dfn::kernel

// Number formats, correct rounding into them and ULP distances, all computed with MPFR (not with the host's
// float arithmetic, which is what is being measured).
#include <cmath>
#include <limits>

#include "accuracy.h"

namespace hlslc::accuracy {

double MaxFinite(const Format& f) { return std::ldexp(2.0 - std::ldexp(1.0, 1 - f.p), f.emax); }

double RoundTo(const mpfr_t t, const Format& f) {
  if (mpfr_nan_p(t)) return std::numeric_limits<double>::quiet_NaN();
  if (mpfr_inf_p(t)) return mpfr_sgn(t) > 0 ? HUGE_VAL : -HUGE_VAL;
  if (mpfr_zero_p(t)) return mpfr_signbit(t) ? -0.0 : 0.0;
  long e = long(mpfr_get_exp(t)) - 1;  // 2^e <= |t| < 2^(e+1)
  mpfr_t r;
  mpfr_init2(r, f.p);
  double out;
  if (e < f.emin && f.denormals) {
    // the denormal grid: integer multiples of 2^(emin - p + 1), ties to even
    Big q;
    mpfr_mul_2si(q.v, t, -(f.emin - f.p + 1), MPFR_RNDN);
    mpfr_rint(q.v, q.v, MPFR_RNDN);
    mpfr_mul_2si(q.v, q.v, f.emin - f.p + 1, MPFR_RNDN);
    out = mpfr_get_d(q.v, MPFR_RNDN);
    if (out == 0) out = mpfr_signbit(t) ? -0.0 : 0.0;
  } else {
    mpfr_set(r, t, MPFR_RNDN);
    out = mpfr_get_d(r, MPFR_RNDN);
    if (std::fabs(out) < std::ldexp(1.0, f.emin)) out = std::signbit(out) ? -0.0 : 0.0;  // flushed
    if (std::fabs(out) > MaxFinite(f)) out = std::copysign(f.saturate ? MaxFinite(f) : HUGE_VAL, out);
  }
  mpfr_clear(r);
  return out;
}

double RoundTo(double x, const Format& f) {
  Big b(x);
  return RoundTo(b.v, f);
}

long UlpExp(const mpfr_t t, const Format& f) {
  long e = f.emax;
  if (mpfr_zero_p(t)) e = f.emin - 1;
  else if (mpfr_number_p(t)) e = std::min(long(mpfr_get_exp(t)) - 1, long(f.emax));
  if (e < f.emin) return f.denormals ? f.emin - f.p + 1 : f.emin;
  return e - f.p + 1;
}

double UlpError(double v, const mpfr_t t, const mpfr_t unit, const Format& f) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (mpfr_nan_p(t)) return std::isnan(v) ? 0 : kInf;
  if (std::isnan(v)) return kInf;
  double rt = RoundTo(t, f);
  if (std::isinf(v)) return rt == v ? 0 : kInf;
  // beyond the range: the format's own result (a saturated maximum) is the correctly rounded one
  if (f.saturate && v == rt && std::fabs(rt) == MaxFinite(f)) {
    Big m(MaxFinite(f));
    if (mpfr_cmpabs(t, m.v) > 0) return 0;
  }
  if (mpfr_inf_p(t)) return kInf;
  Big d;
  mpfr_set_d(d.v, v, MPFR_RNDN);
  mpfr_sub(d.v, d.v, t, MPFR_RNDN);
  mpfr_abs(d.v, d.v, MPFR_RNDN);
  // below 2^emin a flushing format's unit is 2^emin, whatever the terms (a flushed result is that far off)
  long e = !f.denormals && mpfr_get_exp(t) <= f.emin ? std::max(UlpExp(unit, f), long(f.emin)) : UlpExp(unit, f);
  mpfr_mul_2si(d.v, d.v, -e, MPFR_RNDN);
  return mpfr_get_d(d.v, MPFR_RNDU);
}

double Rng::LogUniform(int lo, int hi, bool sign, const Format& f) {
  int e = lo + int(Bits() % uint64_t(hi - lo + 1));
  uint64_t m = Bits() >> (64 - (f.p - 1));
  double x = std::ldexp(1.0 + std::ldexp(double(m), 1 - f.p), e);
  if (sign && (Bits() & 1)) x = -x;
  return e < f.emin ? RoundTo(x, f) : x;
}

}  // namespace hlslc::accuracy

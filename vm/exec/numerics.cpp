#include "vm/exec/numerics.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace hlslc::vm {

namespace {
constexpr std::string_view kPrecisionNames[] = {"fp32", "fp24", "fp16", "pp", "ref"};
constexpr std::string_view kMathNames[] = {"exact", "d3d9"};
constexpr std::string_view kZeroInfNames[] = {"nan", "zero"};

// Rounds finite nonzero x to `frac` fraction bits at its own exponent, or at `minExp` below it (the subnormal
// quantum). Both scalings are by powers of two and exact in double for the formats here; nearbyint rounds to
// nearest even in the default rounding mode, which the VM never changes.
double RoundTo(double x, int frac, int minExp) {
  int e = std::ilogb(x);
  int q = (e < minExp ? minExp : e) - frac;
  return std::ldexp(std::nearbyint(std::ldexp(x, -q)), q);
}
}  // namespace

std::optional<Precision> ParsePrecision(std::string_view name) {
  for (size_t i = 0; i < std::size(kPrecisionNames); ++i)
    if (kPrecisionNames[i] == name) return Precision(i);
  return std::nullopt;
}

std::string_view PrecisionName(Precision p) { return kPrecisionNames[size_t(p)]; }

std::optional<MathMode> ParseMathMode(std::string_view name) {
  for (size_t i = 0; i < std::size(kMathNames); ++i)
    if (kMathNames[i] == name) return MathMode(i);
  return std::nullopt;
}

std::string_view MathModeName(MathMode m) { return kMathNames[size_t(m)]; }

std::optional<ZeroTimesInf> ParseZeroTimesInf(std::string_view name) {
  for (size_t i = 0; i < std::size(kZeroInfNames); ++i)
    if (kZeroInfNames[i] == name) return ZeroTimesInf(i);
  return std::nullopt;
}

std::string_view ZeroTimesInfName(ZeroTimesInf z) { return kZeroInfNames[size_t(z)]; }

// Rounds a normal double to `frac` fraction bits by its bit pattern: adding half an ulp of the target minus one,
// plus the lowest kept bit, then clearing the dropped bits, is round to nearest even; a carry out of the
// significand bumps the exponent, which is the right result. Only for finite x (the callers check).
double RoundBits(double x, int frac) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  const int drop = 52 - frac;
  b += (uint64_t(1) << (drop - 1)) - 1 + ((b >> drop) & 1);
  b &= ~((uint64_t(1) << drop) - 1);
  std::memcpy(&x, &b, sizeof x);
  return x;
}

double RoundFp24(double x) {
  if (!std::isfinite(x)) return x;
  constexpr double kMax = 0x1.ffffp63;  // (2 - 2^-16) * 2^63
  double r = RoundBits(x, 16);  // at its own exponent (double subnormals are far below 2^-62: flushed below)
  if (std::fabs(r) < 0x1p-62) return std::copysign(0.0, x);
  if (std::fabs(r) > kMax) return std::copysign(kMax, x);
  return r;
}

double RoundFp16(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  double r = std::fabs(x) >= 0x1p-14 ? RoundBits(x, 10) : RoundTo(x, 10, -14);  // subnormals: the 2^-24 grid
  if (std::fabs(r) > 65504.0) return std::copysign(HUGE_VAL, x);
  return r;
}

float RoundFp16(float x) { return float(RoundFp16(double(x))); }

double TruncateBits(double x, int bits) {
  if (!std::isfinite(x) || x == 0) return x;
  int q = std::ilogb(x) - bits;
  return std::ldexp(std::trunc(std::ldexp(x, -q)), q);
}

float TruncateBits(float x, int bits) { return float(TruncateBits(double(x), bits)); }

}  // namespace hlslc::vm

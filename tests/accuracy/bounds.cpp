// The error bounds `hlslc_accuracy --check` asserts (docs/accuracy.md explains each). They are a priori bounds
// of the evaluation the VM documents, not the measured maxima: a regression that loses accuracy fails the check,
// a measurement that happens to be better than the bound does not.
#include <cmath>
#include <map>

#include "accuracy.h"

namespace hlslc::accuracy {

std::string Model::Name() const {
  return std::string(vm::PrecisionName(numerics.precision)) + "/" + std::string(vm::MathModeName(numerics.math));
}

const Format& ResultFormat(const Model& m, bool vertex) {
  if (vertex) return kFp32;  // the precision models are the pixel shader's
  switch (m.numerics.precision) {
    case vm::Precision::Fp24: return kFp24;
    case vm::Precision::Fp16:
    case vm::Precision::Pp: return kFp16;
    case vm::Precision::Fp32:
    case vm::Precision::Ref: break;
  }
  return kFp32;
}

namespace {

struct Fp32Bound {
  double ulp;
  const char* why;
};

// fp32, exact math: the VM evaluates each instruction in IEEE single, rounding to nearest after every step (no
// fused multiply-add: D3D9's mad is not documented as fused and the portable x86-64 baseline has no FMA).
// Terms-unit ops are measured in ULPs of the sum of the magnitudes of their terms; each rounding step then costs
// at most half of that unit.
const std::map<std::string, Fp32Bound>& Fp32Exact() {
  static const std::map<std::string, Fp32Bound> table = {
      {"add", {0.5, "one rounding"}},
      {"sub", {0.5, "one rounding"}},
      {"mul", {0.5, "one rounding"}},
      {"mad", {1.0, "two roundings (a*b, +c), unit: |a*b|+|c|"}},
      {"dp2add", {2.0, "four roundings, unit: sum of |terms|"}},
      {"dp3", {2.5, "five roundings, unit: sum of |terms|"}},
      {"dp4", {3.5, "seven roundings, unit: sum of |terms|"}},
      {"crs", {1.5, "three roundings per component, unit: sum of |terms|"}},
      {"lrp", {2.0, "b-c rounded (|s| times half its ULP: up to one unit), then *s and +c (half each), unit: |s(b-c)|+|c|"}},
      {"dst", {0.5, "one rounding (y = a.y*b.y), the rest exact"}},
      {"rcp", {0.5, "one IEEE division"}},
      {"rsq", {1.5, "sqrt then division: 0.5 ULP + the sqrt rounding (2^-24 relative, < 1 ULP)"}},
      {"exp", {1.0, "glibc exp2f (not correctly rounded; allowed 1 ULP)"}},
      {"expp", {1.0, "glibc exp2f (not correctly rounded; allowed 1 ULP)"}},
      {"log", {1.0, "glibc log2f (not correctly rounded; allowed 1 ULP)"}},
      {"logp", {1.0, "glibc log2f (not correctly rounded; allowed 1 ULP)"}},
      {"pow", {1.0, "glibc powf (not correctly rounded; allowed 1 ULP)"}},
      {"lit", {1.0, "glibc powf for z, the rest exact"}},
      {"sincos", {1.0, "glibc sinf/cosf (not correctly rounded; allowed 1 ULP)"}},
      {"nrm", {4.5, "relative error < 4.5 * 2^-24: x²+y²+z² (3, halved by the sqrt), sqrt, division, product"}},
      {"frc", {1.0, "x - floor(x): one rounding; below 1 the result is clamped to 1 - 2^-24"}},
      {"min", {0, "exact"}},
      {"max", {0, "exact"}},
      {"abs", {0, "exact"}},
      {"cmp", {0, "exact"}},
      {"slt", {0, "exact"}},
      {"sge", {0, "exact"}},
      {"sgn", {0, "exact"}},
  };
  return table;
}

}  // namespace

int D3d9Bits(const std::string& op) {
  // vm/exec/machine.cpp GuaranteedBits, from the MSDocs instruction pages (rcp/rsq: abs error 2^-22 on (1,2) and
  // (1,4); exp/log: 21 bits; expp/logp: 10 bits; pow: 15 bits)
  if (op == "rcp" || op == "rsq" || op == "exp" || op == "log") return 21;
  if (op == "expp" || op == "logp") return 10;
  if (op == "pow") return 15;
  return 0;
}

Bound BoundFor(const Op& op, const Domain& d, const Model& m) {
  Bound b;
  auto it = Fp32Exact().find(op.name);
  if (it == Fp32Exact().end()) return {0, -1, "no bound"};
  b.maxUlp = it->second.ulp;
  b.why = it->second.why;
  const Format& f = ResultFormat(m, op.vertex);
  if (f.p != kFp32.p && b.maxUlp > 0) {
    // computed in fp32, then rounded once to the narrower format: half a unit plus the fp32 error in its units
    b.maxUlp = 0.5 + b.maxUlp * std::ldexp(1.0, f.p - kFp32.p);
    if (!f.denormals) b.maxUlp += 0.5;  // results below 2^emin flush to zero: up to one unit of 2^emin
    b.why = std::string("fp32 (") + b.why + ") rounded to " + f.name;
    if (op.name == "frc" && b.maxUlp < 1) {
      // where the rounding would reach 1.0 the result is the format's largest value below 1: less than one unit
      b.maxUlp = 1;
      b.why += ", at most the largest value below 1";
    }
  }
  if (int bits = D3d9Bits(op.name); bits && m.numerics.math == vm::MathMode::D3D9) {
    // d3d9 cuts the result to `bits` fraction bits, toward zero: less than 2^(fraction bits - bits) units more
    b.maxUlp += std::ldexp(1.0, f.p - 1 - bits);
    b.why += ", cut to " + std::to_string(bits) + " fraction bits (d3d9)";
  }
  // MSDocs rcp/rsq: absolute error at most 2^-22 on (1, 2) and (1, 4) (a statement about full precision)
  if (f.p == kFp32.p && ((op.name == "rcp" && d.name == "(1, 2)") || (op.name == "rsq" && d.name == "(1, 4)"))) b.absErr = 0x1p-22;
  return b;
}

}  // namespace hlslc::accuracy

// hlslc_accuracy: the VM's arithmetic measured against MPFR (docs/accuracy.md).
//
// Every operation is run on the real VM (assembled ps_3_0 or vs_3_0 programs, vm::Load, vm::Machine batches)
// and every lane's result is compared with the exact value computed by MPFR at kPrec bits, in ULPs of the
// model's number format. This header holds the number formats, the high-precision helpers, the operation
// table and the bounds the check mode asserts.
#pragma once
#include <mpfr.h>

#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "vm/exec/numerics.h"

namespace hlslc::accuracy {

constexpr mpfr_prec_t kPrec = 200;  // bits of the reference values

// A binary floating-point format: p significand bits (hidden bit included), normal exponents emin..emax.
struct Format {
  const char* name;
  int p;
  int emin, emax;
  bool denormals;  // gradual underflow; false: results below 2^emin (after rounding) flush to signed zero
  bool saturate;   // finite results beyond the largest saturate to it; false: they round to ±inf (IEEE)
};
// The VM's formats (docs/vm.md, vm/exec/numerics.h): IEEE single and binary16; s16e7 as ATI R300 class parts
// hold it (bias 63, no denormals, saturating).
constexpr Format kFp32{"fp32", 24, -126, 127, true, false};
constexpr Format kFp24{"fp24", 17, -62, 63, false, true};
constexpr Format kFp16{"fp16", 11, -14, 15, true, false};

// One MPFR number at kPrec bits (RAII).
struct Big {
  mpfr_t v;
  Big() { mpfr_init2(v, kPrec); mpfr_set_zero(v, 1); }
  explicit Big(double d) { mpfr_init2(v, kPrec); mpfr_set_d(v, d, MPFR_RNDN); }
  Big(const Big&) = delete;
  Big& operator=(const Big&) = delete;
  ~Big() { mpfr_clear(v); }
};

double MaxFinite(const Format& f);
// `t` rounded to nearest-even in format f (overflow to ±inf, underflow to the denormal grid or to zero).
double RoundTo(const mpfr_t t, const Format& f);
double RoundTo(double x, const Format& f);
// log2 of the unit in the last place of format f at the value t: 2^(max(e, emin) - p + 1) where 2^e <= |t| <
// 2^(e+1), e capped at emax; for formats without denormals the unit below 2^emin is 2^emin (the gap to zero).
long UlpExp(const mpfr_t t, const Format& f);
// |v - t| in ULPs of f at the value `unit` (normally t itself). +inf when v is not t rounded to f but a NaN or
// an infinity; 0 when both are the same infinity (or t rounds to that infinity).
double UlpError(double v, const mpfr_t t, const mpfr_t unit, const Format& f);

// Deterministic samples (fixed seed; std::mt19937_64's sequence is fixed by the standard, and the distributions
// below are ours, so every platform draws the same inputs).
class Rng {
 public:
  explicit Rng(uint64_t seed) : g_(seed) {}
  double Unit() { return double(g_() >> 11) * 0x1p-53; }  // [0, 1)
  uint64_t Bits() { return g_(); }
  double Uniform(double lo, double hi, const Format& f) { return RoundTo(lo + (hi - lo) * Unit(), f); }
  // Magnitudes log-uniform over [2^lo, 2^(hi+1)) with every significand of f equally likely, signed or not.
  double LogUniform(int lo, int hi, bool sign, const Format& f);
  // Over the whole finite range of f (denormals included where f has them).
  double Full(bool sign, const Format& f) { return LogUniform(f.emin - (f.denormals ? f.p - 1 : 0), f.emax, sign, f); }

 private:
  std::mt19937_64 g_;
};

// Inputs of one sample: up to three source vectors (exact values of the format, held in doubles).
using Vec4 = std::array<double, 4>;
using Inputs = std::array<Vec4, 3>;

struct Domain {
  std::string name;  // as printed in the tables
  std::function<void(Rng&, const Format&, Inputs&)> draw;
};

// How a result is measured: at the exact result, or at the magnitude of the terms of a sum of products
// (sum of |a_i b_i| plus |c|), which is what the rounding steps of an unfused evaluation are bounded by.
enum class Unit : uint8_t { Result, Terms };

struct Op {
  std::string name;        // table name; also the mnemonic unless `text` says otherwise
  bool vertex = false;     // vs_3_0 (the vertex-only instructions) instead of ps_3_0
  bool perComponent = true;  // one sample per component (4 per lane); else one sample (a vector) per lane
  int nsrc = 1;
  std::string text;        // vector ops: the instruction ("nrm{pp} r0, v0"); {pp} becomes _pp for the pp model
  bool scalar = false;     // per-component scalar instruction: one instruction per component (rcp r0.x, v0.x)
  uint8_t compare = 0xF;   // vector ops: the result components compared
  Unit unit = Unit::Result;
  // Exact result: per-component ops read in[s][0] and write out[0]; vector ops read and write whole vectors.
  std::function<void(const Inputs&, std::array<Big, 4>& out)> exact;
  // Unit::Terms: the magnitude each compared component is measured at.
  std::function<void(const Inputs&, std::array<Big, 4>& out)> terms;
  std::vector<Domain> domains;
};

std::vector<Op> AllOps();

// A measured model: the VM's Numerics plus whether the instructions carry _pp.
struct Model {
  vm::Numerics numerics;
  bool pp = false;
  std::string Name() const;
};
// The format the result of an instruction is held in under model m (vertex shaders stay fp32).
const Format& ResultFormat(const Model& m, bool vertex);

// The bound the check mode asserts for one op/domain under one model, and the reason it is what it is.
struct Bound {
  double maxUlp = 0;      // maximum error in the op's unit
  double absErr = -1;     // >= 0: also the maximum absolute error (the MSDocs figures on their interval)
  std::string why;
  std::string knownAbs;   // a known deviation of the VM from absErr: reported, not a check failure
};
Bound BoundFor(const Op& op, const Domain& d, const Model& m);
// The fraction bits math mode d3d9 keeps of an op's result (0: the op is exact in d3d9 too).
int D3d9Bits(const std::string& op);

}  // namespace hlslc::accuracy

// The numeric model of a render, chosen per render (`hlslc render --precision/--math`, a scene's `precision`
// and `math` keys, the variants of `hlslc trade`): the precision the pixel shader's registers hold and the
// accuracy of its operations. docs/vm.md states each rule and its source. The default (fp32, exact) is the
// plain float path; a model costs only when it is chosen.
#pragma once
#include <cstdint>
#include <optional>
#include <string_view>

namespace hlslc::vm {

enum class Precision : uint8_t {
  Fp32,  // IEEE single everywhere (the default)
  Fp24,  // pixel shader registers, inputs, constants and texture results in s16e7 (ATI R300 class)
  Fp16,  // s10e5 everywhere in the pixel shader
  Pp,    // _pp instructions at s10e5, the rest fp32 (NV3x class)
  Ref,   // double precision: the reference the others are measured against
};

enum class MathMode : uint8_t {
  Exact,  // correctly rounded results
  D3D9,   // the least accuracy the D3D9 documentation allows for each operation
};

// 0 * inf in mul, mad, dp3, dp4, lrp and the matrix ops: IEEE NaN (the default, what the compiler's constant
// folder computes) or 0 (what D3D9-era hardware returned; docs/vm.md "Precision models and numeric rules").
enum class ZeroTimesInf : uint8_t { Nan, Zero };

struct Numerics {
  Precision precision = Precision::Fp32;
  MathMode math = MathMode::Exact;
  ZeroTimesInf zeroTimesInf = ZeroTimesInf::Nan;
  bool operator==(const Numerics&) const = default;
};

std::optional<Precision> ParsePrecision(std::string_view name);  // fp32 fp24 fp16 pp ref
std::string_view PrecisionName(Precision p);
std::optional<MathMode> ParseMathMode(std::string_view name);    // exact d3d9
std::string_view MathModeName(MathMode m);
std::optional<ZeroTimesInf> ParseZeroTimesInf(std::string_view name);  // nan zero
std::string_view ZeroTimesInfName(ZeroTimesInf z);

// The storage formats of the models. Each rounds to nearest, ties to even (no D3D9 document names a rounding
// mode; IEEE 754's default), and passes inf and NaN through unchanged. Exact: the input is a double, the
// result the nearest value of the format (docs/vm.md gives each decision and its source).
// s16e7 (fp24, ATI R300 class): 16 fraction bits, exponent bias 63; results below 2^-62 in magnitude flush to
// signed zero (no denormals) and finite results beyond the largest, (2 - 2^-16) * 2^63, saturate to it.
double RoundFp24(double x);
// s10e5 (fp16, IEEE 754 binary16): 10 fraction bits, bias 15; subnormals down to 2^-24 are kept, results that
// round beyond 65504 become +-inf.
double RoundFp16(double x);
float RoundFp16(float x);
// IEEE single from double (the narrowing of the double engine: fp24 and ref results handed back as float).
inline float RoundFp32(double x) { return float(x); }

// Math mode d3d9: `x` with its significand cut to `bits` fraction bits, toward zero (the least accuracy the
// D3D9 documents allow for an operation guaranteed to `bits` bits; docs/vm.md). Zeros, inf, NaN unchanged.
double TruncateBits(double x, int bits);
float TruncateBits(float x, int bits);

}  // namespace hlslc::vm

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

struct Numerics {
  Precision precision = Precision::Fp32;
  MathMode math = MathMode::Exact;
  bool operator==(const Numerics&) const = default;
};

std::optional<Precision> ParsePrecision(std::string_view name);  // fp32 fp24 fp16 pp ref
std::string_view PrecisionName(Precision p);
std::optional<MathMode> ParseMathMode(std::string_view name);    // exact d3d9
std::string_view MathModeName(MathMode m);

}  // namespace hlslc::vm

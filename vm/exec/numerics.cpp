#include "vm/exec/numerics.h"

namespace hlslc::vm {

namespace {
constexpr std::string_view kPrecisionNames[] = {"fp32", "fp24", "fp16", "pp", "ref"};
constexpr std::string_view kMathNames[] = {"exact", "d3d9"};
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

}  // namespace hlslc::vm

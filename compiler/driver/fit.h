// "Which shader version does this shader need, and why does it not fit the lower ones?" For every entry point
// (or every pass of an effect) and every profile of its stage: fits or not, slots used / limit, registers, and
// the first reason with its location; then the lowest profile that fits.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "compiler/driver/driver.h"

namespace hlslc::driver {

struct FitRow {
  std::string profile;
  bool supported = true;  // false: the device (caps) does not run this profile
  bool compiled = false;
  bool fits = false;
  profiles::Usage usage;
  profiles::Profile limits;  // as the device runs it (caps applied)
  std::string reason;     // first diagnostic, fxc format
  int reasonCode = 0;
  int errors = 0;         // every violation counted
};

struct FitEntry {
  std::string label;  // "technique Phong, pass P0, PixelShader" or the entry name
  std::string entry;
  std::string args;  // the pass's uniform arguments as written, "(1, GlowColor)"; empty without
  isa::ShaderType stage = isa::ShaderType::Pixel;
  std::vector<FitRow> rows;
  std::string lowest;  // lowest hardware profile that fits ("" = none)
};

struct FitOptions {
  CompileOptions compile;              // file, includes, defines, readFile; target and entry are set per row
  std::string entry;                   // plain HLSL: the entry point (-E)
  std::optional<isa::ShaderType> stage;  // plain HLSL: the stage (else inferred from the signature)
  const profiles::Caps* caps = nullptr;
};

std::vector<FitEntry> Fit(const std::string& source, const FitOptions& options, std::string& error);
std::string FormatFit(const std::string& file, const std::vector<FitEntry>& entries, const profiles::Caps* caps, bool json);
std::string FormatProfiles(const profiles::Caps* caps, bool json, bool sources);

}  // namespace hlslc::driver

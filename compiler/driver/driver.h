// The compiler as a library: source text in, listing and bytecode out, diagnostics in a DiagEngine.
// No global state: any number of compilations may run in one process.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compiler/support/diag.h"
#include "profiles/check.h"
#include "vm/isa/isa.h"

namespace hlslc::driver {

// Nanoseconds spent in each stage, summed over the compile (an effect's every shader): for the compile benchmark.
// Measured only when CompileOptions::stageTimes points at one (the clock is read twice per stage).
struct StageTimes {
  double pp = 0, parse = 0, sema = 0, opt = 0, codegen = 0, emit = 0, check = 0;
};

struct CompileOptions {
  std::string file;             // path (names the file in diagnostics)
  std::string target;           // vs_1_1 ... ps_3_0, fx_2_0
  std::string entry = "main";
  std::vector<std::string> includeDirs;
  std::vector<std::pair<std::string, std::string>> defines;
  bool rowMajor = false;        // /Zpr
  int optLevel = 1;             // /Od = 0
  bool disableOptimizations = false;  // /Od: optLevel 0 and, as in fxc, /Gfp unless /Gfa is given
  bool warningsAsErrors = false;
  bool preprocessOnly = false;  // /P
  bool traceIr = false;         // --dump-ir
  // Counted loops with a constant trip and no continue/return are unrolled by opt::Unroll rather than by the
  // front end (sema::EntryRequest::unrollPass); --sema-unroll (hidden, for comparisons) turns it off
  bool unrollPass = true;
  bool partialPrecision = false;  // /Gpp: _pp on every pixel shader instruction
  bool preferFlowControl = false; // /Gfp: every if and loop the profile can keep stays flow control
  bool avoidFlowControl = false;  // /Gfa: only [branch]/[loop] and loops that cannot be unrolled stay flow control
                                  // (neither: fxc's default; docs/flow-control.md)
  bool stripReflection = false;   // /Qstrip_reflect: no constant table (CTAB) in the bytecode
  bool upgradePs1x = false;       // /Gec: ps_1_x targets compile as ps_2_0 (fxc's backwards-compatibility mode)
  bool traceIncludes = false;     // /Vi: CompileResult::includeTrace lists every #include
  std::string commandLine;      // echoed in the listing header
  std::function<std::optional<std::string>(const std::string&)> readFile;
  // Profile lookup (fit --caps passes the device's view of each profile); default profiles::FindProfile.
  std::function<const profiles::Profile*(const std::string&)> profileFor;
  StageTimes* stageTimes = nullptr;  // the benchmark's per-stage split (null: not measured)
  // A shader profile target compiled as an effect pass compiles it: `entry` with the uniform arguments of state
  // `passState[2]` of pass `passState[1]` of technique `passState[0]` (`compile vs_2_0 VS(2, Tint)`), as fit
  // does for each pass. Empty: no arguments (a `uniform` entry parameter is a constant `$name`).
  std::vector<int> passState;
};

struct ShaderResult {
  std::string label;      // "technique Phong, pass P0, PixelShader" for effects; empty otherwise
  std::string technique, pass, state;  // effects: where the shader was compiled from
  std::string profile;
  std::string entry;
  std::string listing;
  std::vector<uint32_t> tokens;
  isa::SlotCount slots;
  int temps = 0;
  profiles::Usage usage;  // the checker's counts
  bool fits = false;
};

struct CompileResult {
  bool ok = false;
  std::vector<ShaderResult> shaders;
  std::string preprocessed;
  std::string irTrace;
  std::string includeTrace;  // /Vi
  std::vector<std::string> includes;  // every file #included (resolved paths, first use order): for -MD depfiles
  // Global parameters that carry a semantic (float4x4 m : WORLDVIEWPROJECTION), for automatic binding.
  std::vector<std::pair<std::string, std::string>> parameterSemantics;
  // sampler S = sampler_state { Texture = <T>; MinFilter = Linear; ... }: state names and values as written.
  struct SamplerInfo {
    std::string name, texture;
    std::vector<std::pair<std::string, std::string>> states;
  };
  std::vector<SamplerInfo> samplers;
};

// Compiles `source`. Diagnostics go to `diags` (whose SourceManager is `sm`).
CompileResult Compile(const std::string& source, const CompileOptions& options, SourceManager& sm, DiagEngine& diags);

}  // namespace hlslc::driver

// libFuzzer target: HLSL / .fx source -> the compiler at every profile (in-process driver API), the fit report,
// and the compiled bytecode through the decoder, the disassembler and the VM loader.
// Oracle: bytecode that the compiler produced must decode and load in the VM.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "compiler/driver/driver.h"
#include "compiler/driver/fit.h"
#include "common.h"
#include "vm/exec/machine.h"
#include "vm/isa/isa.h"

using namespace hlslc;

namespace {

constexpr size_t kMaxLen = 1 << 16;

const char* const kProfiles[] = {"vs_1_1", "vs_2_0", "vs_2_a", "vs_2_x", "vs_2_sw", "vs_3_0", "vs_3_sw",
                                 "ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4", "ps_2_0", "ps_2_a", "ps_2_b",
                                 "ps_2_x", "ps_2_sw", "ps_3_0", "ps_3_sw", "fx_2_0"};

driver::CompileOptions BaseOptions() {
  driver::CompileOptions o;
  o.file = "fuzz.fx";
  o.defines = {{"FUZZ", "1"}};
  o.readFile = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  return o;
}

void CheckShaders(const driver::CompileResult& r, const std::string& target) {
  if (!r.ok) return;
  for (const auto& s : r.shaders) {
    isa::DecodeError de;
    auto prog = isa::Decode(s.tokens, de);
    if (!prog) {
      if (fuzz::Oracles()) fuzz::Fail("compiled " + target + " bytecode does not decode: " + de.message);
      continue;
    }
    (void)isa::Disassemble(*prog);
    (void)isa::CountSlots(*prog);
    std::string err;
    if (!vm::Load(s.tokens, err) && fuzz::Oracles())
      fuzz::Fail("compiled " + target + " (" + s.profile + ") bytecode does not load in the VM: " + err);
  }
}

void CompileOne(const std::string& src, driver::CompileOptions o) {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileResult r = driver::Compile(src, o, sm, diags);
  (void)diags.FormatAll(DiagFormat::Clang, false);
  CheckShaders(r, o.target);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > kMaxLen) return 0;
  std::string src(reinterpret_cast<const char*>(data), size);
  // A cheap, stable choice among the variants below, so that each input runs a few compilations only.
  uint32_t h = 2166136261u;
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;

  // Entry points: main, and the samples' VS / PS when the text names them.
  std::vector<std::string> entries;
  for (const char* e : {"main", "VS", "PS"})
    if (src.find(e) != std::string::npos) entries.push_back(e);
  if (entries.empty()) entries.push_back("main");
  const bool effect = src.find("technique") != std::string::npos;

  // The fit path compiles every profile of the stage (the profile rows), the report as text and JSON. An empty
  // entry means "the passes of the effect's techniques".
  std::vector<std::string> fitEntries;
  if (effect) fitEntries.push_back("");
  else fitEntries = entries;
  for (const auto& e : fitEntries) {
    driver::FitOptions fo;
    fo.compile = BaseOptions();
    fo.entry = e;
    std::string error;
    auto fit = driver::Fit(src, fo, error);
    (void)driver::FormatFit("fuzz.fx", fit, nullptr, (h & 1) != 0);
  }

  // The effect path, and the bytecode of one profile per entry (chosen by the input) through the decoder and
  // the VM loader, with one of the options that change code generation: /Od, /O3, /Zpr, /Gpp, /WX, /P.
  if (effect) {
    driver::CompileOptions o = BaseOptions();
    o.target = "fx_2_0";
    CompileOne(src, o);
  }
  constexpr size_t kN = sizeof(kProfiles) / sizeof(kProfiles[0]) - 1;  // without fx_2_0
  for (size_t k = 0; k < entries.size(); ++k) {
    driver::CompileOptions o = BaseOptions();
    o.entry = entries[k];
    o.target = kProfiles[(h / 2 + k * 7) % kN];
    switch ((h >> 8) % 8) {
      case 0: o.optLevel = 0; break;
      case 1: o.optLevel = 3; break;
      case 2: o.rowMajor = true; break;
      case 3: o.partialPrecision = true; break;
      case 4: o.warningsAsErrors = true; break;
      case 5: o.preprocessOnly = (h >> 12) % 4 == 0; break;
      default: break;
    }
    CompileOne(src, o);
  }
  return 0;
}

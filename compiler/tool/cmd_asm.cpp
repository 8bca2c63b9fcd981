// hlslc asm and hlslc disasm: assembly text <-> bytecode.
#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <sstream>

#include "compiler/effect/effect.h"
#include "compiler/support/files.h"
#include "compiler/tool/commands.h"
#include "profiles/check.h"
#include "vm/isa/assemble.h"
#include "vm/isa/isa.h"

namespace hlslc::tool {

std::string Bytes(const std::vector<uint32_t>& tokens) {
  std::string s(tokens.size() * 4, '\0');
  std::memcpy(s.data(), tokens.data(), s.size());
  return s;
}

int Disasm(const std::vector<std::string>& args) {
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    std::printf("usage: hlslc disasm <file.bin|file.fxo>\n  prints the assembly of Direct3D 9 shader bytecode (the /Fc format), or the parameters, techniques,\n  passes, states and shaders of an fx_2_0 effect binary (/T fx_2_0 /Fo)\n");
    return 0;
  }
  if (args.size() != 1) {
    std::fprintf(stderr, "usage: hlslc disasm <file.bin>\n");
    return 2;
  }
  auto data = ReadFile(args[0]);
  if (!data) {
    std::fprintf(stderr, "%s: error: cannot open file\n", args[0].c_str());
    return 1;
  }
  std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(data->data()), data->size());
  if (effect::IsEffectBinary(bytes)) {  // an fx_2_0 effect (.fxo): its parameters, techniques and shaders
    std::string error;
    auto fx = effect::ReadEffect(bytes, error);
    if (!fx) {
      std::fprintf(stderr, "%s: error: malformed fx_2_0 effect: %s\n", args[0].c_str(), error.c_str());
      return 1;
    }
    std::fputs(effect::Listing(*fx).c_str(), stdout);
    return 0;
  }
  if (data->size() % 4) {
    std::fprintf(stderr, "%s: error: size %zu is not a multiple of 4 bytes\n", args[0].c_str(), data->size());
    return 1;
  }
  std::vector<uint32_t> tokens(data->size() / 4);
  std::memcpy(tokens.data(), data->data(), data->size());
  isa::DecodeError err;
  auto prog = isa::Decode(tokens, err);
  if (!prog) {
    std::fprintf(stderr, "%s: error: token %zu: %s\n", args[0].c_str(), err.tokenOffset, err.message.c_str());
    return 1;
  }
  std::fputs(isa::Disassemble(*prog).c_str(), stdout);
  isa::SlotCount s = isa::CountSlots(*prog);
  std::printf("\n// approximately %d instruction slots used\n", s.Total());
  return 0;
}

// hlslc asm file.asm -o file.bin
int Asm(const std::vector<std::string>& args) {
  std::string in, out;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::printf("usage: hlslc asm <file.asm> -o <file.bin>\n"
                  "  assembles Microsoft shader assembly (vs_1_1 ... ps_3_0) to bytecode; the program must fit the\n"
                  "  profile its version line names (registers, slots, instruction set), as the profile checker says\n");
      return 0;
    }
    if (args[i] == "-o" && i + 1 < args.size()) out = args[++i];
    else if (in.empty()) in = args[i];
    else {
      std::fprintf(stderr, "usage: hlslc asm <file.asm> -o <file.bin>\n");
      return 2;
    }
  }
  if (in.empty() || out.empty()) {
    std::fprintf(stderr, "usage: hlslc asm <file.asm> -o <file.bin>\n");
    return 2;
  }
  auto text = ReadFile(in);
  if (!text) {
    std::fprintf(stderr, "%s: error: cannot open file\n", in.c_str());
    return 1;
  }
  isa::AsmError err;
  auto prog = isa::Assemble(*text, err);
  if (!prog) {
    std::fprintf(stderr, "%s(%d): error: %s\n", in.c_str(), err.line, err.message.c_str());
    return 1;
  }
  // The program must fit the profile its version token names (fxc's assembler rejects r40 in ps_2_0 too).
  if (const profiles::Profile* profile = profiles::FindProfile(prog->version.Name())) {
    profiles::CheckResult check = profiles::Check(*prog, *profile);
    for (const profiles::Violation& v : check.violations) {
      if (v.instruction >= 0)
        std::fprintf(stderr, "%s: error X%d: instruction %d: %s\n", in.c_str(), v.code, v.instruction + 1, v.message.c_str());
      else
        std::fprintf(stderr, "%s: error X%d: %s\n", in.c_str(), v.code, v.message.c_str());
    }
    if (!check.Fits()) return 1;
  }
  std::vector<uint32_t> tokens = isa::Encode(*prog);
  isa::DecodeError de;
  if (!isa::Decode(tokens, de)) {
    std::fprintf(stderr, "%s: error: %s\n", in.c_str(), de.message.c_str());
    return 1;
  }
  std::string error;
  if (!WriteFileAtomic(out, Bytes(tokens), error)) {
    std::fprintf(stderr, "hlslc: error: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hlslc::tool

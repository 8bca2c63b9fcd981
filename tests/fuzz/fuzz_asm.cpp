// libFuzzer target: shader-assembly text -> isa::Assemble -> Encode -> Decode -> Disassemble -> Assemble again,
// plus slot counting and the VM loader on the bytes.
// Oracle: when the decoder accepts the assembled tokens, their disassembly assembles back to the same tokens
// (the round trip the golden tests check on every listing).
#include <cstddef>
#include <cstdint>
#include <string>

#include "common.h"
#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"
#include "vm/isa/isa.h"

using namespace hlslc;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 16)) return 0;
  std::string text(reinterpret_cast<const char*>(data), size);
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  if (!prog) return 0;
  std::vector<uint32_t> tokens = isa::Encode(*prog);
  (void)isa::CountSlots(*prog);
  std::string err;
  (void)vm::Load(tokens, err);

  isa::DecodeError de;
  auto decoded = isa::Decode(tokens, de);
  // The assembler does not check which registers a version may write (mov oPos in ps_2_0 assembles); the
  // decoder does. Such programs are not round-tripped.
  if (!decoded) return 0;
  std::string listing = isa::Disassemble(*decoded);
  for (const auto& inst : decoded->code) (void)isa::FormatInstruction(inst, decoded->version);
  isa::AsmError ae2;
  auto again = isa::Assemble(listing, ae2);
  if (!again) {
    if (fuzz::Oracles())
      fuzz::Fail("disassembly does not assemble (line " + std::to_string(ae2.line) + ": " + ae2.message + "):\n" + listing);
    return 0;
  }
  if (isa::Encode(*again) != tokens && fuzz::Oracles()) fuzz::Fail("asm -> disasm -> asm changes the bytes:\n" + listing);
  return 0;
}

// IR -> Direct3D 9 instructions.
//   select.cpp   chooses instructions on virtual registers: source modifiers (neg), swizzles, _sat folding,
//                results written straight into output registers and into the components of a composed vector,
//                literal constants packed into def registers, read-port and swizzle legalisation, X4532;
//                variables (Load/Store) as temps, relative addressing (mova a0 / aL), the flow-control markers
//   flow.cpp     plans the flow control before selection (docs/architecture.md "Flow control and relative
//                addressing"): each If static (if b#), dynamic (if_comp) or predicated (setp + (p0)), each Loop
//                rep i# or loop aL, i#, the i#/b# registers, texture reads hoisted out of divergent flow (X4121)
//   regalloc.cpp assigns virtual registers to r# components (vectors keep identity placement, scalars pack into
//                free components), minimising the number of registers
//   emit.cpp     builds the isa::Program (dcl, def, code), the constant table, the listing and the C header
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "compiler/ir/ir.h"
#include "profiles/profiles.h"
#include "vm/isa/inline_list.h"

namespace hlslc::codegen {

enum class OperandKind : uint8_t { VReg, Input, ConstReg, Sampler, ConstInt, ConstBool, Predicate, LoopCounter };
enum class RelKind : uint8_t { None, A0, AL };  // ConstReg read as c[a0.x + id] / c[aL + id]

struct Operand {
  OperandKind kind = OperandKind::VReg;
  uint32_t id = 0;                 // vreg, input index, constant register number, sampler register
  std::array<int8_t, 4> lane{-1, -1, -1, -1};  // per instruction lane: logical component of the base read there
  bool neg = false;
  isa::SrcMod mod = isa::SrcMod::None;  // ps_1_x: 1-x, _bias, _bx2 (neg is applied on top)
  RelKind rel = RelKind::None;
  uint32_t relValue = 0;  // A0: the ir value a0.x must hold (selection loads it before the instruction)
};

// An instruction's sources: up to four in place (a D3D9 instruction has at most four), more on the heap.
// Building, copying and moving an MInst then allocates nothing (a std::vector per instruction was a third of
// selection's allocations).
using OperandList = isa::InlineList<Operand, 4>;

struct Dest {
  bool isOutput = false;
  uint32_t id = 0;     // vreg or output index
  uint8_t mask = 0;    // logical components written (vreg) / components of the output register
  bool isFixed = false;  // a fixed register (ps_1_x: texcoord t0 / tex t0; a0; p0)
  isa::RegType fixedType = isa::RegType::Texture;
};

struct MInst {
  isa::Opcode op = isa::Opcode::Nop;
  Dest dst;
  bool hasDst = true;
  bool sat = false;
  int8_t shift = 0;        // ps_1_x result modifier: 1 _x2, 2 _x4, -1 _d2
  bool pp = false;         // partial precision (half arithmetic in ps_2_0+)
  bool dstNotSrc = false;  // nrm/pow: destination must differ from the sources
  bool componentWise = true;  // operand lanes are indexed by destination component (else by position: dp3/dp4)
  uint8_t control = 0;        // if_comp / break_comp / setp comparison (1 gt, 2 eq, 3 ge, 4 lt, 5 ne, 6 le)
  int8_t predicate = 0;       // 1: (p0) instr, -1: (!p0) instr
  OperandList srcs;
  SourceLoc loc;
};

struct VReg {
  uint8_t width = 1;   // logical components
  bool vector = false; // identity placement
  int fixedOutput = -1;
  int fixedReg = -1;   // must live in r<fixedReg> (ps_1_x: the colour in r0, texld r<stage>)
  // after allocation
  bool variable = false;  // a Load/Store variable: written in several places, live around loops it is used in
  int reg = -1;
  int comp = 0;  // scalars: the physical component
};

struct ConstDef {
  int reg;
  std::array<float, 4> v;
  uint8_t used;  // components holding a value
};

struct IntDef {  // defi i#, count, start, step, 0 (a loop's constant trip count)
  int reg;
  std::array<int32_t, 4> v;
};

struct RegisterBinding {
  int uniform;  // index into ir::Function::uniforms
  int reg;      // first register
  int count;
  char set;     // 'c', 's', 'i', 'b'
};

struct Selection {
  std::vector<MInst> code;
  std::vector<VReg> vregs;
  std::vector<ConstDef> defs;
  std::vector<IntDef> defis;
  std::vector<RegisterBinding> bindings;
  std::vector<int> inputReg;    // ir input index -> v#/t# register (-1 unused)
  std::vector<int> outputReg;   // ir output index -> register number of its type
  std::vector<uint8_t> inputMask;  // components read
  int tempsUsed = 0;
  // Profiles that limit dependent reads (ps_2_0, ps_2_x without the caps bit): the checker counts them per register (a register that ever held a texture
  // result taints what is later read from it, whatever the write mask), so the allocator keeps texture
  // coordinates and texture results out of registers that a deeper read tainted (regalloc.cpp).
  bool registerLevelDependentReads = false;
};

// Selects instructions; reports X4532 for operations the profile cannot express. nullopt on error.
std::optional<Selection> Select(const ir::Function& f, const profiles::Profile& profile, DiagEngine& diags);
// Assigns r# registers (the profile checker reports X4560 when more are used than the profile has).
void AllocateRegisters(Selection& sel);

struct Output {
  isa::Program program;
  std::vector<SourceLoc> locs;  // per program instruction: the HLSL expression it came from (dcl/def: none)
  std::string listing;     // /Fc text
  std::vector<uint32_t> tokens;
  isa::SlotCount slots;
};

// Builds the program, CTAB and listing. `commandLine` goes into the listing header.
// partialPrecision (/Gpp) marks every pixel shader instruction _pp.
Output Emit(const ir::Function& f, const Selection& sel, const profiles::Profile& profile,
            const std::string& commandLine, bool partialPrecision = false);
std::string HeaderFile(const Output& out, const std::string& variableName);

// Output register (type, index) for an ir output in this profile.
std::pair<isa::RegType, int> OutputRegister(const ir::Signature& s, const profiles::Profile& p, int sequential);
std::pair<isa::RegType, int> InputRegister(const ir::Signature& s, const profiles::Profile& p, int sequential);

}  // namespace hlslc::codegen

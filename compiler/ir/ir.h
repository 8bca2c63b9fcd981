// The typed IR between the front end and code generation: an SSA list of vector operations in program order,
// with structured control flow (If/Else/EndIf, Loop/EndLoop, Break, BreakIf) expressed as marker instructions
// in that same list, and mutable variables (Load/Store) for values that live across blocks.
// Each instruction defines one value (its index); arguments refer to earlier instructions. Passes rewrite
// arguments and mark instructions dead; Compact() renumbers. Verify() checks every invariant (the rules are
// listed under "Structure" below) and runs between passes.
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "compiler/support/diag.h"
#include "vm/isa/inline_list.h"
#include "vm/isa/isa.h"

namespace hlslc::ir {

enum class Op : uint8_t {
#define IR_OP(name, text, arity) name,
#include "compiler/ir/ir_ops.def"
#undef IR_OP
};
const char* OpName(Op op);
// Inline: the verifier and every pass ask these of each instruction.
inline int OpArity(Op op) {
  static constexpr int8_t kArity[] = {
#define IR_OP(name, text, arity) arity,
#include "compiler/ir/ir_ops.def"
#undef IR_OP
  };
  return kArity[size_t(op)];
}
// Control-flow markers and memory operations: passes keep them and their relative order (never DCE/CSE them,
// except that an unused Load may be removed).
inline bool IsMarker(Op op) {  // If, Else, EndIf, Loop, EndLoop, Break, BreakIf
  switch (op) {
    case Op::If: case Op::Else: case Op::EndIf: case Op::Loop: case Op::EndLoop: case Op::Break: case Op::BreakIf:
      return true;
    default: return false;
  }
}
inline bool HasSideEffect(Op op) {  // markers, Store, Output, Kill
  return IsMarker(op) || op == Op::Store || op == Op::Output || op == Op::Kill;
}
inline bool HasValue(Op op) { return !HasSideEffect(op); }  // false for markers, Store, Output and Kill

using ValueId = uint32_t;

// One component of a value: the front end keeps variables as lists of these, and the flatten pass merges them.
struct CompRef {
  ValueId id;
  uint8_t c;
  bool operator==(const CompRef& o) const { return id == o.id && c == o.c; }
};

// An instruction's arguments: the subset of std::vector's interface the compiler uses, with up to four values
// stored in place (every well-formed instruction has at most four: a Compose's parts are at least one component
// wide and it is at most four wide) and more on the heap. Building, copying and moving an instruction then
// allocates nothing: one std::vector per instruction was a third of the compiler's allocations.
class ArgList : public isa::InlineList<ValueId, 4> {
 public:
  ArgList() = default;
  ArgList(std::initializer_list<ValueId> l) : InlineList(l) {}
  ArgList(const std::vector<ValueId>& v) : InlineList(v.data(), v.size()) {}  // NOLINT: converts as before
  ArgList& operator=(std::initializer_list<ValueId> l) { return *this = ArgList(l); }
  ArgList& operator=(const std::vector<ValueId>& v) { return *this = ArgList(v); }
};

// ============================================================================================================
// Structure (the contract between the front end, the passes and code generation; Verify() enforces it)
// ============================================================================================================
//
// BLOCKS. `Function::insts` is one list in program order. Marker instructions delimit blocks:
//     If c  <then-block>  [Else  <else-block>]  EndIf
//     Loop  <body-block>  EndLoop
// The list outside every marker is the root block. Blocks nest properly (an If opened inside a loop body closes
// inside it); an Else belongs to the innermost open If and appears at most once. Markers have no value, and
// their `width` is 1. The root block is the function body; it runs once from top to bottom.
//
// VALUES ACROSS BLOCKS. A value may be used only where its definition dominates the use: the definition comes
// earlier in the list AND lies in the same block as the use or in a block that encloses it (is still open at
// the use). A value defined in a then-block is therefore invisible in the else-block and after EndIf; a value
// defined in a loop body is invisible after EndLoop and is recomputed every iteration. Anything that flows out
// of a block, or around a loop's back edge, goes through a mutable variable (below): Store inside, Load after.
// There are no phi nodes.
//
// IF. `If c`: arg 0 is a scalar (width 1); the then-block runs when c != 0 (the front end passes 0/1 bools, so
// codegen may emit `if_ne c, 0`, `if b#` for a bool uniform, or predication). param = FlowHint: Branch (the
// front end's flow choice keeps it) or Flatten (opt::Flatten, first in the pipeline after opt::Unroll, turns it
// into selects; it turns every If into selects where keepFlowControl is off). Codegen sees only Ifs that stay.
// opt::Unroll keeps only the taken block of an If whose condition is a constant in a copy.
//
// LOOP. `Loop`: param = index into `Function::loops` (LoopInfo). The body runs at most `LoopInfo::trip` times
// (a constant, or an int uniform read at run time: rep i# / loop aL, i#); a Break or a true BreakIf leaves the
// innermost loop early (BreakIf c = `break_ne c, 0`). EndLoop goes back to the top of the body. Loops whose own
// condition is not a fixed count are expressed as an upper-bound trip count plus a BreakIf at the top of the
// body (fxc's `rep` + `break_comp` pattern); LoopInfo::boundOnly says the trip is only the bound.
// LoopIndex(loop) (width 1, arity 0) is the loop's counter `start + k * step` in iteration k (aL); it may be
// used only inside that loop (it is defined by the Loop marker, so it dominates the whole body).
// LoopInfo::hint Unroll (sema's counted loops with a constant trip, EntryRequest::unrollPass), and every loop of a
// target without flow control: opt::Unroll replaces the loop by `trip` copies of its body, LoopIndex by constants;
// a Break/BreakIf on a run-time value becomes an exit flag and If [Flatten] guards over the rest of the copies.
//
// NO CONTINUE, NO RETURN OPS. D3D9 has no `continue`, and the front end gives every function one exit: `continue`
// and an early `return` inside control flow become a flag variable plus an If guarding the rest of the iteration
// (or function), as fxc does; the return value is a variable Loaded at the end. Outputs (Op::Output) appear only
// in the root block, after all control flow, once per output register.
//
// DISCARD. Op::Kill (discard when any component < 0) may appear in any block of a pixel shader. The front end
// passes -1 for discard and x for clip(x); inside an If [Flatten] opt::Flatten makes them -C and x * C (C = the
// 0/1 conjunction of the enclosing flattened conditions).
//
// VARIABLES. `Function::vars` lists mutable variables (VarInfo): `elements` vectors of `width` components each
// (elements > 1 for a local array). Load(var) [param2 = constant element, optional arg 0 = scalar index added to
// it] reads one element (width = the var's width); Store(var) [arg 0 = value of the var's width, optional arg 1 =
// scalar index] writes one whole element (no write mask: the front end composes the element first). Stores and
// Loads are ordered side effects: passes keep their relative order and never CSE two Loads across a Store of
// the same var. A Load of a never-stored element reads 0. An index is an integer-valued float (the front end
// truncates it); out of range: the element is clamped to [0, elements).
// Passes: `Promote` (opt/promote.cpp, mem2reg) replaces the Loads/Stores of code without markers with SSA values
// (a run-time index becomes fxc's select chain over the elements); structured code keeps them, and there CODEGEN
// SEES ONLY CONSTANT-ELEMENT Load/Store (each (var, element) becomes a temp register): the front end emits no
// run-time-index Load/Store inside kept flow control.
//
// RELATIVE ADDRESSING OF UNIFORMS. UniformIndexed: param = uniform, param2 = constant register offset n inside
// it, arg 0 = scalar index in registers (element index * registers per element, integer-valued). Value = the
// float4 register `base(uniform) + n + index` (width 4; take components with Swizzle). Codegen: `mova a0.x, idx`
// + `c[a0.x + base + n]`, or `c[aL + base + n]` when arg 0 is a LoopIndex (vs_3_0/ps_3_0 aL). A constant index
// never reaches codegen as UniformIndexed (the front end emits Op::Uniform for it).
//
// PRECISION. Every value carries `partial`: true when HLSL computes it in `half` (min precision). The front end
// sets it on every instruction whose result type is half (including intrinsics: dot, pow, step, lerp, ...);
// passes that replace or expand an instruction give the new instructions the original's `partial`; codegen marks
// a pixel-shader instruction `_pp` when its `partial` is set. `kind` says how the front end typed the value
// (float, int = integer-valued float, bool = 0/1 float); it is informational for passes (all arithmetic is float).
//
// STRAIGHT-LINE FORM. With `opt::Target::keepFlowControl` false (the profiles without flow control: ps_1_x,
// ps_2_0, vs_1_1), sema unrolls every loop it does not leave to opt::Unroll, and opt::Unroll, opt::Flatten and
// opt::Promote remove every Loop, If and Load/Store: after them the function is one root block with no markers, no
// Load/Store and no LoopIndex. Elsewhere the ifs and loops the flow choice keeps (sema/flow_choice.cpp,
// docs/flow-control.md) stay and codegen/flow.cpp emits them. UniformIndexed can remain in straight-line form (vs_1_1
// `mova`); codegen reports X4511 where a profile cannot index. IsStraightLine() tests this form.
//
// PASSES ON STRUCTURED IR. A pass that appends instructions and calls opt::Reorder must give each appended
// value users whose definitions it dominates once placed: Reorder places an appended value before the first of
// its users lifted to the innermost block enclosing all its users (before that block's child If/Loop marker when
// the first user is nested deeper). CSE reuses a value only where its block is still open. DCE keeps every
// side effect (markers, Store, Output, Kill) and removes unused Loads.
//
// EXAMPLE (ps_3_0 with keepFlowControl: `float4 r = 0; for (int i = 0; i < n; i++) { if (i == 2) break; r += a[i]; }`):
//     %0:4 = const 0, 0, 0, 0
//     store r[0], %0
//     loop #0 trip=n[0] index=0+k*1          (LoopInfo: tripUniform = n, usesIndex)
//       %3:1 = loopindex #0
//       ...   %7:1 = <i == 2 as 0/1>
//       breakif %7
//       %8:4 = uniformidx a[0 +, %3           (c[aL + base(a)])
//       %9:4 = load r[0]
//       %10:4 = add %9, %8
//       store r[0], %10
//     endloop
//     %11:4 = load r[0]
//     output COLOR0, %11

enum class FlowHint : uint8_t { None = 0, Branch = 1, Flatten = 2, Loop = 3, Unroll = 4 };
// Lrp's param: 0 the arithmetic lrp. kLrpPick: a select of an element by an index (arg 0 a 0/1 weight), which at a
// constant weight is the picked operand exactly (sema picks the element of a constant index). kLrpSelect: a ?:
// (arg 0 a 0/1 condition), the picked operand at a constant weight unless both operands are constants too (then
// it folds through the arithmetic, as sema folds a literal ?:). The front end marks only the ones whose weight
// becomes constant when opt::Unroll unrolls the loop (sema/unroll_loop.cpp); at run time all three are lrp.
constexpr int kLrpPick = 1, kLrpSelect = 2;
enum class ValueKind : uint8_t { Float = 0, Int = 1, Bool = 2 };

// Tex's (and TexGrad's) param2: the dimension (kTex1D 1, kTex2D 2, kTexCube 3, kTexVolume 4) plus at most one
// of kTexLod (tex*Dlod: texldl, arg 0 float4 with the level in w), kTexProj (tex*Dproj: texldp, arg 0 float4
// divided by w) and kTexBias (tex*Dbias: texldb, arg 0 float4 with the bias in w).
constexpr int kTex1D = 1, kTex2D = 2, kTexCube = 3, kTexVolume = 4;
constexpr int kTexLod = 16, kTexProj = 32, kTexBias = 64;
// Above the flags: which sampler member of a struct uniform's sampler part (Uniform::samplerMembers) is read.
constexpr int kTexSamplerShift = 8;
inline int TexDimension(int param2) { return param2 & (kTexLod - 1); }
inline int TexSamplerMember(int param2) { return param2 >> kTexSamplerShift; }
inline bool TexExplicitLod(int param2) { return (param2 & kTexLod) != 0; }
inline bool TexProjected(int param2) { return (param2 & kTexProj) != 0; }
inline bool TexBiased(int param2) { return (param2 & kTexBias) != 0; }
// Coordinate components the sample reads: 4 with a control (lod, proj, bias), else 1, 2 or 3 by dimension.
inline int TexCoordWidth(int param2) {
  if (param2 & (kTexLod | kTexProj | kTexBias)) return 4;
  int d = TexDimension(param2);
  return d == kTex1D ? 1 : d == kTex2D ? 2 : 3;
}

struct Inst {
  Op op = Op::Const;
  uint8_t width = 4;
  ArgList args;
  std::array<float, 4> f{};       // Const
  std::array<uint8_t, 4> swz{};   // Swizzle
  int param = 0, param2 = 0;
  bool dead = false;
  bool partial = false;  // computed in half precision (HLSL half): pixel shaders mark it _pp
  ValueKind kind = ValueKind::Float;
  SourceLoc loc;
};

// A mutable variable (see "Structure": VARIABLES).
struct VarInfo {
  std::string name;    // for listings and messages ("i", "a[]", "$ret", "$cont")
  uint8_t width = 4;   // components of one element
  int elements = 1;    // array length (1 = not an array)
  bool partial = false;
  ValueKind kind = ValueKind::Float;
  SourceLoc loc;
};

// A loop's trip count and counter (see "Structure": LOOP).
struct LoopInfo {
  int trip = 1;               // iterations when tripUniform < 0 (1..255 for rep/loop; larger counts are bounds)
  int tripUniform = -1;       // >= 0: the trip count is this int uniform's x (i#), read when the loop starts
  int tripUniformReg = 0;     // register offset inside that uniform
  int start = 0, step = 1;    // LoopIndex = start + k * step (loop aL, i#: i#.y = start, i#.z = step)
  bool boundOnly = false;     // the body starts with a BreakIf (the loop's condition); trip is an upper bound
  bool usesIndex = false;     // a LoopIndex of this loop exists (loop aL rather than rep)
  FlowHint hint = FlowHint::None;  // [loop] / [unroll]
  SourceLoc loc;
};

// A shader input or output bound by semantic.
struct Signature {
  std::string semantic;  // upper case without index: POSITION, TEXCOORD, COLOR
  int index = 0;
  uint8_t width = 4;     // components the shader declares
  SourceLoc loc;
  // A pixel shader input that fxc ignores unless the shader reads it (POSITION below ps_3_0: the vertex shader's
  // output struct reused as the pixel shader's input). The driver drops it after the passes, or reports X4502
  // at `loc` when a live instruction still reads it.
  bool ignoredUnlessRead = false;
  // TEXCOORD0_centroid / COLOR0_pp: a pixel shader input declared with dcl_centroid / dcl_pp
  bool centroid = false, partial = false;
};

// What the constant table (CTAB) and the listing's Parameters section need about a uniform.
struct Uniform {
  std::string name;
  std::string typeText;  // as declared: float4x4, sampler2D, ...
  enum class Class : uint8_t { Scalar, Vector, MatrixRows, MatrixColumns, Object, Struct } cls = Class::Vector;
  enum class Kind : uint8_t { Float, Int, Bool, Sampler2D, SamplerCube, Sampler, Sampler1D, Sampler3D } kind = Kind::Float;
  int rows = 1, cols = 4, elements = 1;
  int regCount = 1;       // float4 registers (or samplers) the uniform spans
  int explicitReg = -1;   // register(c#)
  bool rowMajor = false;
  SourceLoc loc;
  // A struct uniform's members, in declaration order; each (numeric) member starts a register. A member of a
  // struct type has its own members (cls Struct). `type` is the table's D3DXPT: FLOAT 3, INT 2, BOOL 1, VOID 0.
  struct Member {
    std::string name, typeText;
    Class cls = Class::Vector;
    int rows = 1, cols = 4, elements = 1;
    int type = 3;                  // D3DXPARAMETER_TYPE as the CTAB stores it: 0 void (a struct), 1 bool, 2 int, 3 float
    std::vector<Member> members;   // a struct member's own members
  };
  std::vector<Member> members;
  // The sampler members of a struct uniform (struct Mat { float4 tint; sampler2D tex; }; Mat m;) are a uniform of
  // their own, of the same name and struct type, in the SAMPLER register set: regCount samplers, one per member
  // in member order (nested structs' too), each with its kind and type text. A Tex reads member k through
  // TexSamplerMember(param2) == k. Empty for every other uniform.
  struct SamplerMember {
    Kind kind = Kind::Sampler2D;
    std::string typeText;
  };
  std::vector<SamplerMember> samplerMembers;
};

struct Function {
  isa::ShaderType stage = isa::ShaderType::Vertex;
  std::string name;
  std::vector<Inst> insts;
  std::vector<Signature> inputs, outputs;
  std::vector<Uniform> uniforms;
  std::vector<VarInfo> vars;    // mutable variables (Load/Store param)
  std::vector<LoopInfo> loops;  // Loop / LoopIndex param
};

// Builder with eager constant folding (used by the front end).
class Builder {
 public:
  explicit Builder(Function& f) : f_(f) {}
  ValueId Add(Inst inst);
  ValueId Const(std::array<float, 4> v, int width, const SourceLoc& loc);
  ValueId Unary(Op op, ValueId a, int width, const SourceLoc& loc);
  ValueId Binary(Op op, ValueId a, ValueId b, int width, const SourceLoc& loc);
  ValueId Ternary(Op op, ValueId a, ValueId b, ValueId c, int width, const SourceLoc& loc);
  ValueId Swizzle(ValueId a, const std::vector<uint8_t>& comps, const SourceLoc& loc);
  ValueId Compose(const std::vector<ValueId>& parts, const SourceLoc& loc);
  // The value made of `comps` in order: all literals fold to one constant, runs of components of one value are
  // one swizzle each, composed.
  ValueId Gather(const std::vector<CompRef>& comps, const SourceLoc& loc);
  Function& Func() { return f_; }

 private:
  Function& f_;
};

// How the target computes the operations whose instruction sequence depends on the profile: legalize rewrites
// slt/sge, cmp, nrm, pow and abs where the instruction is missing, and pow-expand turns pow(x, 1..16) into
// multiplications. A folded value must be the bits the emitted code would compute at run time.
struct EvalTarget {
  bool slt = true, cmp = true, nrm = true, pow = true, abs = true;  // the instruction exists
  bool powExpand = true;                                            // pow-expand runs (not ps_1_x, not /Od)
  // select-fold runs (pixel shaders from ps_2_0): an lrp on a 0/1 weight is an exact pick there (cmp), elsewhere
  // the lrp arithmetic w * (b - c) + c (which rounds b, and turns an infinite side into NaN)
  bool selectExact = true;
};

// Evaluates an operation whose arguments are all constants (the constant-folding rules, shared by the builder
// and the ConstFold pass), in float with the VM's rules for each instruction (vm/exec/machine.cpp), so a folded
// literal expression has the bits the same expression computes at run time. `target` null (the front end, which
// does not know the profile): an operation whose code differs between profiles folds only where every profile
// computes the same bits. Returns nullopt when an argument is not constant or the op has no value.
std::optional<std::array<float, 4>> Evaluate(const Function& f, const Inst& inst, const EvalTarget* target = nullptr);
// pow-expand: the exponent k when n is an integer 1..16 (pow(x, n) becomes multiplications), else 0.
int PowExpandExponent(float n);
// pow-expand's multiplications for x^k (binary exponentiation, in the order pow-expand emits them).
float PowChain(float x, int k);

std::string Print(const Function& f);
// Checks every rule of "Structure" plus the per-op width rules; on failure `error` names the instruction.
bool Verify(const Function& f, std::string& error);
// True when `f` has no markers, Load/Store or LoopIndex (the form the straight-line codegen consumes).
bool IsStraightLine(const Function& f);
// True when `v` is a scalar slt/sge of two scalars: the comparison a D3D9 if_comp/break_comp/setp can test
// directly (`if_lt a, b`). legalize keeps such a comparison when an If/BreakIf is its only user even where the
// profile has no slt (the instruction is never emitted: codegen/flow.cpp's ConditionOf folds it into the
// branch), so the two must agree on this one rule.
bool IsBranchComparison(const Function& f, ValueId v);
// IsMarker, HasSideEffect: at the top of this file (inline).
// For each instruction, the index of the marker that opens its block (-1 = root block); for an If the matching
// Else (or -1) and EndIf, for a Loop the matching EndLoop (`match`). Valid only on IR that passed Verify.
struct BlockMap {
  std::vector<int> parent;  // opening marker of the block containing each instruction
  std::vector<int> match;   // If -> EndIf, Else -> EndIf, Loop -> EndLoop, EndIf -> If, EndLoop -> Loop; else -1
  std::vector<int> elseOf;  // If -> its Else or -1
};
BlockMap MapBlocks(const Function& f);
// Removes dead instructions and renumbers values.
void Compact(Function& f);
// Number of live uses of each value.
std::vector<int> UseCounts(const Function& f);

}  // namespace hlslc::ir

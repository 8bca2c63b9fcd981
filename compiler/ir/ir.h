// The typed IR between the front end and code generation: a straight-line SSA list of vector operations.
// Each instruction defines one value (its index); arguments refer to earlier instructions. Passes rewrite
// arguments and mark instructions dead; Compact() renumbers. Verify() checks every invariant and runs
// between passes.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compiler/support/diag.h"
#include "vm/isa/isa.h"

namespace hlslc::ir {

enum class Op : uint8_t {
#define IR_OP(name, text, arity) name,
#include "compiler/ir/ir_ops.def"
#undef IR_OP
};
const char* OpName(Op op);
int OpArity(Op op);
bool HasValue(Op op);  // false for Output and Kill

using ValueId = uint32_t;

struct Inst {
  Op op = Op::Const;
  uint8_t width = 4;
  std::vector<ValueId> args;
  std::array<float, 4> f{};       // Const
  std::array<uint8_t, 4> swz{};   // Swizzle
  int param = 0, param2 = 0;
  bool dead = false;
  bool partial = false;  // computed in half precision (HLSL half): pixel shaders mark it _pp
  SourceLoc loc;
};

// A shader input or output bound by semantic.
struct Signature {
  std::string semantic;  // upper case without index: POSITION, TEXCOORD, COLOR
  int index = 0;
  uint8_t width = 4;     // components the shader declares
  SourceLoc loc;
};

// What the constant table (CTAB) and the listing's Parameters section need about a uniform.
struct Uniform {
  std::string name;
  std::string typeText;  // as declared: float4x4, sampler2D, ...
  enum class Class : uint8_t { Scalar, Vector, MatrixRows, MatrixColumns, Object, Struct } cls = Class::Vector;
  enum class Kind : uint8_t { Float, Int, Bool, Sampler2D, SamplerCube, Sampler } kind = Kind::Float;
  int rows = 1, cols = 4, elements = 1;
  int regCount = 1;       // float4 registers (or samplers) the uniform spans
  int explicitReg = -1;   // register(c#)
  bool rowMajor = false;
  SourceLoc loc;
};

struct Function {
  isa::ShaderType stage = isa::ShaderType::Vertex;
  std::string name;
  std::vector<Inst> insts;
  std::vector<Signature> inputs, outputs;
  std::vector<Uniform> uniforms;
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
bool Verify(const Function& f, std::string& error);
// Removes dead instructions and renumbers values.
void Compact(Function& f);
// Number of live uses of each value.
std::vector<int> UseCounts(const Function& f);

}  // namespace hlslc::ir

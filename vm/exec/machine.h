// The virtual GPU's shader core: executes validated D3D9 bytecode over batches of lanes in SoA layout
// (one lane per vertex or pixel; pixel batches are 2x2 quads so derivatives work).
//
// Design: Load() pre-decodes the program once into XInst records (register files resolved, swizzles unpacked,
// flow-control targets matched). Run() executes each instruction over the whole batch under an execution mask;
// the per-instruction dispatch cost is paid once per batch, not once per lane. Every register write goes
// through Machine::Write (write mask, _sat, shift, execution mask), the single place where precision models
// (fp24, fp16, fp16 for _pp, ps_1_x fixed point) round results; inputs round once at the start of Run and
// constants as they are read.
//
// Numerics (vm/exec/numerics.h, docs/vm.md "Precision models and numeric rules"): the model is chosen per
// Machine (constructor or SetNumerics) and applies to pixel shaders ps_2_0 and later. Vertex shaders and ps_1_x
// (fixed point) run fp32 under fp24/fp16/pp and in double under ref. Execution has two engines, one source:
// float (fp32, fp16, pp) and double (fp24, ref). The float engine is the default path and rounds nothing
// unless the model asks. Under the double engine the registers live in double (RegD); Run widens the float
// registers (Reg) into them first (exact) and narrows them back after, so callers that set inputs and read
// results through Reg work under every model, and RegD gives ref's unrounded results.
#pragma once
#include <array>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "vm/exec/numerics.h"
#include "vm/isa/isa.h"

namespace hlslc::vm {

// ---- The batch layout (what the interpreter, the rasterizer and vm/jit share) ----
// A batch is kLanes invocations: 64 lanes = 16 quads of 2x2 pixels (lane 4q + p is pixel p of quad q, p = x + 2y
// inside the quad), or 64 vertices. A register is `Vec`: 4 components of kLanes floats each, component-major
// (SoA: reg[c][lane]); the register file is one array of Vec (Machine::regs_, 64-byte aligned, so every
// component row is 256 bytes and 64-byte aligned), register `index` of file `f` at regs_[base_[f] + index]
// (base_ from kFileSizes in machine.cpp). Lane masks are LaneMask bit sets, bit = lane.
constexpr int kLanes = 64;  // 16 quads
using LaneMask = uint64_t;
constexpr LaneMask kAllLanes = ~LaneMask(0);
using Lanes = std::array<float, kLanes>;
using Vec = std::array<Lanes, 4>;
template <class T>
using VecT = std::array<std::array<T, kLanes>, 4>;
using VecD = VecT<double>;

// Storage for register files: 64-byte aligned (cache lines, AVX-512 loads).
template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U> AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(64)); }
  template <class U> bool operator==(const AlignedAllocator<U>&) const { return true; }
};
template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

// Register files of the batch, flattened into one array (see machine.cpp for the layout).
enum class File : uint8_t { Temp, Input, Texture, Const, ConstInt, ConstBool, Sampler, RastOut, AttrOut, Output, ColorOut,
                            DepthOut, Addr, Loop, Predicate, Misc, Label };

struct XSrc {
  File file = File::Temp;
  uint16_t index = 0;
  std::array<uint8_t, 4> swz{0, 1, 2, 3};
  isa::SrcMod mod = isa::SrcMod::None;
  bool relative = false;
  File relFile = File::Addr;
  uint8_t relComp = 0;
};

struct XDst {
  File file = File::Temp;
  uint16_t index = 0;
  uint8_t mask = 0xF;
  bool sat = false, pp = false;
  int8_t shift = 0;
};

struct XInst {
  isa::Opcode op = isa::Opcode::Nop;
  uint8_t control = 0;
  XDst dst;
  std::array<XSrc, 4> src;
  uint8_t nsrc = 0;
  bool predicated = false;
  XSrc pred;
  int target = -1;  // if/else -> else/endif; loop/rep -> endloop/endrep; call -> label position
};

enum class ExecStatus { Ok, StepLimit, CallDepth, BadProgram };

// One instruction of the float engine resolved for one Machine (vm/exec/plan-inl.h): a handler specialised for
// the opcode and operand form, with the component rows of its operands (the swizzle applied) as pointers into
// the Machine's registers and broadcast constants. fn == nullptr: the instruction takes the generic path.
struct PlanStep {
  void (*fn)(const PlanStep&) = nullptr;
  float* o[4] = {};            // the destination's rows (the write mask's components)
  const float* s[3][4] = {};   // per source, the row read for each component
  uint32_t andBits[3] = {~0u, ~0u, ~0u}, xorBits[3] = {};  // the source modifier as bit operations (neg, abs)
  uint8_t mask = 0;
  bool round = false;  // the model rounds the result (fp16, _pp under pp)
};

class Machine;
// The seam where a batch is executed: Machine::Run hands the batch to the runner when one is set (vm/jit
// compiles the program to native code behind it), else it interprets. A runner reads and writes the registers
// in the layout above and must give the interpreter's results bit for bit.
struct FragmentLayout;
struct FragmentBatch;
class ShaderRunner {
 public:
  virtual ~ShaderRunner() = default;
  virtual ExecStatus Run(Machine& m) = 0;
  // The fused fragment stage (vm/exec/engine.h FragmentLayout; vm/raster/tile.cpp calls it instead of its own
  // interpolation, Run and depth and colour writes): false when this runner has none for the layout. Called
  // once per draw and thread (concurrently from the draw's threads), before any RunFragments.
  virtual bool PrepareFragments(const FragmentLayout&) { return false; }
  virtual ExecStatus RunFragments(Machine&, FragmentBatch&) { return ExecStatus::BadProgram; }
};

struct Texture {
  int width = 0, height = 0;
  int depth = 1;                         // > 1: a volume texture (dcl_volume, tex3D)
  int faces = 1;                         // 6 for cube maps
  std::vector<std::vector<float>> mips;  // per level: faces * d * w * h * 4 floats (each side halves, down to 1)
};

enum class Filter : uint8_t { Point, Linear, None };
enum class Address : uint8_t { Wrap, Clamp, Mirror };
struct SamplerState {
  const Texture* texture = nullptr;
  Filter minFilter = Filter::Linear, magFilter = Filter::Linear, mipFilter = Filter::None;
  Address u = Address::Wrap, v = Address::Wrap, w = Address::Wrap;
};

struct Program {
  isa::Version version;
  std::vector<XInst> code;
  std::vector<std::pair<int, std::array<float, 4>>> defs;
  std::vector<std::pair<int, std::array<int32_t, 4>>> defis;
  std::vector<std::pair<int, bool>> defbs;
  struct Decl {
    File file;
    int index;
    isa::DclUsage usage;
    int usageIndex;
    uint8_t mask;
    isa::SamplerType sampler;
    bool pp = false;  // dcl_pp: the input may be partial precision (the pp model rounds it to s10e5)
  };
  std::vector<Decl> decls;
};

// Decodes, validates (isa::Decode plus register ranges of the version and flow-control structure) and
// pre-decodes. Errors name the instruction.
std::optional<Program> Load(std::span<const uint32_t> tokens, std::string& error);

struct Constants {
  std::vector<std::array<float, 4>> f;    // c#
  std::vector<std::array<int32_t, 4>> i;  // i#
  std::vector<bool> b;                    // b#
};

struct Stats {
  uint64_t instructions = 0;  // instruction executions (per batch)
  uint64_t laneInstructions = 0;
};

class Machine {
 public:
  explicit Machine(const Program& p, Numerics n = {});
  // The model for the next Run (see the header comment for which shaders it applies to).
  void SetNumerics(Numerics n);
  const Numerics& numerics() const { return numerics_; }
  // The precision this program actually runs at under the model: the model's for ps_2_0+, else fp32 (ref: ref).
  Precision EffectivePrecision() const { return effective_; }
  // Per-lane registers of the current batch.
  Vec& Reg(File f, int index);
  // The double registers of the double engine (fp24, ref): after Run, the results before narrowing to float
  // (ref: unrounded). Read-only in effect: Run starts by widening Reg into them, so set inputs through Reg.
  // Under the float engine they are not used (all zero).
  VecD& RegD(File f, int index);
  void SetConstants(const Constants* c) { constants_ = c; }
  void SetSamplers(const std::array<SamplerState, 16>* s) { samplers_ = s; }
  // Lanes that hold real work (the rest are helpers: executed for derivatives, never written out).
  LaneMask liveMask = kAllLanes;
  LaneMask killed = 0;  // lanes discarded by texkill
  uint64_t stepLimit = 1u << 22;  // instructions per Run (one batch: per vertex / per pixel invocation)
  Stats stats;
  // Executes the batch: through `runner` when set, else the interpreter.
  ExecStatus Run();
  ExecStatus Interpret();
  ShaderRunner* runner = nullptr;
  // Clears the batch for the next one: texkill results, and the registers the program can read before it
  // writes them (the rest are written before they are read, so their old values cannot show).
  void Reset();
  // Registers the caller sets before every Run (for the lanes it uses): Reset leaves them alone. Lanes the
  // caller does not set then keep old values; they must be lanes whose results are not used.
  void SetInputs(const std::vector<std::pair<File, int>>& regs);
  const Program& program() const { return p_; }

  // ---- internal state: the interpreter's kernels (vm/exec/run.cpp) and vm/jit work on it; not an API ----
  enum class Rounding : uint8_t { None, Fp24, Fp16, Pp };
  template <class T> VecT<T>& R(File f, int index);
  void Analyze();
  template <class T> void RoundInputs();
  template <class T> void BroadcastConstants();
  template <class T>
  void Sample(const XInst& in, const VecT<T>& coord, int sampler, VecT<T>& out, int mode, const VecT<T>* ddx, const VecT<T>* ddy);

  const Program& p_;
  const Constants* constants_ = nullptr;
  const std::array<SamplerState, 16>* samplers_ = nullptr;
  AlignedVector<Vec> regs_;
  std::array<int, 20> base_{};
  // The component rows Reset clears (register index into regs_ * 4 + component) and the registers the program
  // touches at all.
  std::vector<int> resetRows_, usedSlots_;
  // Constants read without relative addressing, broadcast over the lanes at the start of Run (as the model
  // stores them): constSlots_ names each (file, register); srcSlot_[pc * 5 + k] is the slot of source k (4: the
  // predicate) of instruction pc, or -1. Matrix instructions read their rows from consecutive slots.
  std::vector<std::pair<File, int>> constSlots_;
  std::vector<int> srcSlot_;
  AlignedVector<Vec> constF_;
  AlignedVector<VecD> constD_;
  // What the table holds: the raw values of each slot at the last broadcast, and which table (1 float, 2
  // double, 0 none: the model changed).
  std::vector<std::array<float, 4>> constCache_;
  int constCacheKind_ = 0;
  // Per instruction: the destination is not one of the sources (the result may be computed in place).
  std::vector<uint8_t> inPlace_;
  // No flow control, no predication, not ps_1_x: every instruction runs over the whole batch.
  bool straight_ = false;
  // The planned steps (one per instruction) and what they were built for: the interpreter instantiation (a tag
  // per SIMD target and engine variant; SetNumerics clears it) and the register and constant storage.
  std::vector<PlanStep> plan_;
  bool planSteps_ = true;  // false: every instruction takes the generic path (tests compare the two)
  const void* planTag_ = nullptr;
  const void* planRegs_ = nullptr;
  const void* planConsts_ = nullptr;
  float fixedRange_ = 0;  // ps_1_x fixed-point range (0 = floating point)
  Numerics numerics_;
  Precision effective_ = Precision::Fp32;
  Rounding rounding_ = Rounding::None;
  bool doubleEngine_ = false;
  AlignedVector<VecD> regsD_;
};

}  // namespace hlslc::vm

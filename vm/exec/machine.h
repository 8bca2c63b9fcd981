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
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vm/exec/numerics.h"
#include "vm/isa/isa.h"

namespace hlslc::vm {

constexpr int kLanes = 16;  // 4 quads
using Lanes = std::array<float, kLanes>;
using Vec = std::array<Lanes, 4>;
template <class T>
using VecT = std::array<std::array<T, kLanes>, 4>;
using VecD = VecT<double>;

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

struct Texture {
  int width = 0, height = 0;
  int faces = 1;                         // 6 for cube maps
  std::vector<std::vector<float>> mips;  // per level: faces * w * h * 4 floats
};

enum class Filter : uint8_t { Point, Linear, None };
enum class Address : uint8_t { Wrap, Clamp, Mirror };
struct SamplerState {
  const Texture* texture = nullptr;
  Filter minFilter = Filter::Linear, magFilter = Filter::Linear, mipFilter = Filter::None;
  Address u = Address::Wrap, v = Address::Wrap;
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
  // For an external engine (vm/exec/engine.h, vm/jit): the bound constants, and the interpreter's own texture
  // sampling of the float engine (mode: 0 plain, 1 projected, 2 biased, 3 explicit lod, 4 ddx/ddy given).
  const Constants* constants() const { return constants_; }
  void SampleFloat(const Vec& coord, int sampler, Vec& out, int mode, const Vec* ddx, const Vec* ddy) {
    Sample<float>(XInst{}, coord, sampler, out, mode, ddx, ddy);
  }
  // Lanes that hold real work (the rest are helpers: executed for derivatives, never written out).
  uint32_t liveMask = 0xFFFF;
  uint32_t killed = 0;  // lanes discarded by texkill
  uint64_t stepLimit = 1u << 22;  // instructions per Run (one batch: per vertex / per pixel invocation)
  Stats stats;
  ExecStatus Run();
  void Reset();

 private:
  enum class Rounding : uint8_t { None, Fp24, Fp16, Pp };
  template <class T, bool kZ, bool kRound> ExecStatus RunT();
  template <class T> VecT<T>& R(File f, int index);
  template <class T> VecT<T> Fetch(const XSrc& s);
  template <class T, bool kRound> void Write(const XDst& d, const VecT<T>& v, uint32_t mask);
  template <class T> void RoundInputs();
  template <class T> void WriteLanes(const XDst& d, const VecT<T>& v, uint32_t mask, VecT<T>& r);
  template <class T> [[gnu::noinline]] void RoundWritten(VecT<T>& r, uint8_t writeMask, uint32_t mask);
  template <class T>
  void Sample(const XInst& in, const VecT<T>& coord, int sampler, VecT<T>& out, int mode, const VecT<T>* ddx, const VecT<T>* ddy);

  const Program& p_;
  const Constants* constants_ = nullptr;
  const std::array<SamplerState, 16>* samplers_ = nullptr;
  std::vector<Vec> regs_;
  std::array<int, 20> base_{};
  float fixedRange_ = 0;  // ps_1_x fixed-point range (0 = floating point)
  Numerics numerics_;
  Precision effective_ = Precision::Fp32;
  Rounding rounding_ = Rounding::None;
  bool doubleEngine_ = false;
  std::vector<VecD> regsD_;
};

}  // namespace hlslc::vm

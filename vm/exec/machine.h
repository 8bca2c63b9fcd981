// The virtual GPU's shader core: executes validated D3D9 bytecode over batches of lanes in SoA layout
// (one lane per vertex or pixel; pixel batches are 2x2 quads so derivatives work).
//
// Design: Load() pre-decodes the program once into XInst records (register files resolved, swizzles unpacked,
// flow-control targets matched). Run() executes each instruction over the whole batch under an execution mask;
// the per-instruction dispatch cost is paid once per batch, not once per lane. Every register write goes
// through Machine::Write (write mask, _sat, shift, execution mask), the single place where precision models
// (fp24, fp16 for _pp, ps_1_x fixed point) round.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vm/isa/isa.h"

namespace hlslc::vm {

constexpr int kLanes = 16;  // 4 quads
using Lanes = std::array<float, kLanes>;
using Vec = std::array<Lanes, 4>;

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
  explicit Machine(const Program& p);
  // Per-lane registers of the current batch.
  Vec& Reg(File f, int index);
  void SetConstants(const Constants* c) { constants_ = c; }
  void SetSamplers(const std::array<SamplerState, 16>* s) { samplers_ = s; }
  // Lanes that hold real work (the rest are helpers: executed for derivatives, never written out).
  uint32_t liveMask = 0xFFFF;
  uint32_t killed = 0;  // lanes discarded by texkill
  uint64_t stepLimit = 1u << 22;  // instructions per Run (one batch: per vertex / per pixel invocation)
  Stats stats;
  ExecStatus Run();
  void Reset();

 private:
  Vec Fetch(const XSrc& s);
  void Write(const XDst& d, const Vec& v, uint32_t mask);
  void Sample(const XInst& in, const Vec& coord, int sampler, Vec& out, int mode, const Vec* ddx, const Vec* ddy);

  const Program& p_;
  const Constants* constants_ = nullptr;
  const std::array<SamplerState, 16>* samplers_ = nullptr;
  std::vector<Vec> regs_;
  std::array<int, 20> base_{};
  float fixedRange_ = 0;  // ps_1_x fixed-point range (0 = floating point)
};

}  // namespace hlslc::vm

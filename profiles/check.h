// The profile checker: runs on any bytecode (compiled, assembled or third-party) and reports every way it does
// not fit a profile, each with the number used, the limit and the profile (docs/isa-and-profiles.md).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "profiles/profiles.h"

namespace hlslc::profiles {

struct Usage {
  int arithmetic = 0, texture = 0, flow = 0;
  std::array<int, 2> phaseArithmetic{}, phaseTexture{};  // ps_1_4
  int temps = 0, floatConsts = 0, intConsts = 0, boolConsts = 0, inputs = 0, texcoords = 0, samplers = 0;
  int dependentReadOrder = 0;
  int loopDepth = 0, staticIfDepth = 0, dynamicDepth = 0, staticFlowCount = 0;  // flow control (MeasureFlow)
  int Total() const { return arithmetic + texture + flow; }
};

struct Violation {
  int code;             // fxc number: 5608 prints as X5608
  std::string message;
  int instruction = -1; // index into Program::code, -1 = the whole program
};

struct CheckResult {
  Usage usage;
  std::vector<Violation> violations;
  bool Fits() const { return violations.empty(); }
};

// Flow-control nesting of a program: loop/rep depth, if b# depth, dynamic depth (if_comp, if p0; break_comp and
// breakp need one more free level), the static flow count (if b#, its else, rep, loop, call, callnz b#).
struct FlowUsage {
  int loopDepth = 0, staticIfDepth = 0, dynamicDepth = 0, staticFlowCount = 0;
};
struct FlowViolation {
  int instruction;
  std::string what;  // "loops nested 2 deep", "16 static flow-control instructions" ...
  int used, limit;
};
// Measures the nesting and, with `out`, reports the first instruction exceeding each limit (-1 = unlimited).
// The checker runs it with the target profile's limits, the VM's loader with FlowLimitsFor(version).
FlowUsage MeasureFlow(const isa::Program& program, const FlowLimits& limits, std::vector<FlowViolation>* out);

// Slot cost of one instruction in this profile (documented costs plus the per-profile exceptions).
int SlotCost(const isa::Instruction& inst, const isa::Program& program, const Profile& profile);
CheckResult Check(const isa::Program& program, const Profile& profile);

}  // namespace hlslc::profiles

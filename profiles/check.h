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
  int dependentReadOrder = 0, staticDepth = 0, dynamicDepth = 0;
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

// Slot cost of one instruction in this profile (documented costs plus the per-profile exceptions).
int SlotCost(const isa::Instruction& inst, const isa::Program& program, const Profile& profile);
CheckResult Check(const isa::Program& program, const Profile& profile);

}  // namespace hlslc::profiles

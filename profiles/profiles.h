// Shader profiles (vs_1_1 ... ps_3_sw) as data: profiles.def has one line per value with its source; device caps
// files (profiles/caps/*.toml) override the caps-dependent values. Adding a profile or a card is a data change.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vm/isa/isa.h"

namespace hlslc::profiles {

struct Profile {
  std::string name;
  isa::ShaderType stage = isa::ShaderType::Vertex;
  int major = 0, minor = 0, tokenMinor = 0;
  int slots = 0, arithSlots = 0, texSlots = 0, phases = 1;  // slots -1 = unlimited; split 0 = not split
  int temps = 0, floatConsts = 0, intConsts = 0, boolConsts = 0;
  int inputs = 0, texcoords = 0, samplers = 0, colorOutputs = 0, outputs = 0;
  int constReadPorts = 0, inputReadPorts = 0, tempReadPorts = 0, texReadPorts = 0;  // 0 = no limit
  bool arbitrarySwizzle = false, predication = false, gradients = false;
  int flow = 0, staticFlowDepth = 0, dynamicFlowDepth = 0;  // loop/rep (and call) nesting; if_comp/if p0 nesting
  int staticIfDepth = 0;     // if b# nesting (-1: only staticFlowCount limits it)
  int staticFlowCount = -1;  // static flow instructions in a program (-1 = unlimited)
  int dependentReadOrder = -1;  // -1 = no limit
  int tempRange = 0, constRange = 0;  // ps_1_x fixed point ranges; 0 = floating point
  std::string card;  // set when caps were applied

  isa::Version Version() const { return {stage, uint8_t(major), uint8_t(tokenMinor)}; }
  bool IsPixel() const { return stage == isa::ShaderType::Pixel; }
};

std::span<const Profile> AllProfiles();
const Profile* FindProfile(std::string_view name);
// The source noted for a value ("" when the field is unknown).
std::string_view Source(std::string_view profile, std::string_view field);
// Field names and values of one profile, in file order (for reports).
std::vector<std::pair<std::string, int>> Fields(const Profile& p);

// Flow-control limits of a bytecode version: the largest any profile with that version token allows (_sw included)
// (vm/exec/load.cpp validates programs against them; the checker uses the target profile's own values).
struct FlowLimits {
  int loopDepth = 0, staticIfDepth = 0, dynamicDepth = 0, staticFlowCount = -1;  // -1 = unlimited
};
FlowLimits FlowLimitsOf(const Profile& p);
FlowLimits FlowLimitsFor(isa::Version v);

// A device caps file (TOML): name, source, and the D3DCAPS9 values it reports.
struct Caps {
  std::string name, source;
  int vertexShaderVersion = 0, pixelShaderVersion = 0;  // 0xMm, e.g. 0x30
  int maxVertexShaderConst = -1;
  int vsNumTemps = -1, vsDynamicFlowDepth = -1, vsStaticFlowDepth = -1;
  bool vsPredication = false;
  int psNumTemps = -1, psNumInstructionSlots = -1, psDynamicFlowDepth = -1, psStaticFlowDepth = -1;
  bool psArbitrarySwizzle = false, psPredication = false, psGradients = false, psNoDependentReadLimit = false;
  int maxVertexShader30InstructionSlots = -1, maxPixelShader30InstructionSlots = -1;
};
std::optional<Caps> LoadCaps(const std::string& path, std::string& error);
// The profile as this device runs it; nullopt when the device does not support the profile's version.
std::optional<Profile> ApplyCaps(const Profile& p, const Caps& caps);

}  // namespace hlslc::profiles

// Shader profiles (vs_1_1 ... ps_3_sw) as data, from profiles.def.
#pragma once
#include <span>
#include <string_view>

#include "vm/isa/isa.h"

namespace hlslc::profiles {

struct Profile {
  const char* name;
  isa::ShaderType stage;
  int major, minor, tokenMinor;
  int slots, arithSlots, texSlots;  // -1 = unlimited; 0 split = not split
  int temps, floatConsts, intConsts, boolConsts;
  int inputs, texcoords, samplers;
  int constReadPorts, inputReadPorts;
  bool arbitrarySwizzle, predication;
  int flow;  // 0 none, 1 static, 2 dynamic
  bool gradients;

  isa::Version Version() const { return {stage, uint8_t(major), uint8_t(tokenMinor)}; }
  bool IsPixel() const { return stage == isa::ShaderType::Pixel; }
};

std::span<const Profile> AllProfiles();
const Profile* FindProfile(std::string_view name);

}  // namespace hlslc::profiles

// Device caps files: the D3DCAPS9 values of a real card, applied to the caps-dependent profiles.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0
#include <fmt/format.h>

#include <toml++/toml.h>

#include "profiles/profiles.h"

namespace hlslc::profiles {

namespace {
int ParseVersion(const std::string& s) {
  // "2.0" -> 0x20
  if (s.size() < 3 || s[1] != '.') return 0;
  return ((s[0] - '0') << 4) | (s[2] - '0');
}
}  // namespace

std::optional<Caps> LoadCaps(const std::string& path, std::string& error) {
  auto parsed = toml::parse_file(path);
  if (!parsed) {
    error = fmt::format("{}({},{}): {}", path, parsed.error().source().begin.line, parsed.error().source().begin.column,
                        parsed.error().description());
    return std::nullopt;
  }
  const toml::table& t = parsed.table();
  Caps c;
  c.name = t["name"].value<std::string>().value_or(path);
  c.source = t["source"].value<std::string>().value_or("");
  c.vertexShaderVersion = ParseVersion(t["vertex_shader_version"].value<std::string>().value_or(""));
  c.pixelShaderVersion = ParseVersion(t["pixel_shader_version"].value<std::string>().value_or(""));
  if (!c.vertexShaderVersion || !c.pixelShaderVersion) {
    error = fmt::format("{}: vertex_shader_version and pixel_shader_version (\"2.0\", \"3.0\", ...) are required", path);
    return std::nullopt;
  }
  auto i = [](const toml::node_view<const toml::node>& n, int d) { return int(n.value<int64_t>().value_or(d)); };
  auto b = [](const toml::node_view<const toml::node>& n) { return n.value<bool>().value_or(false); };
  c.maxVertexShaderConst = i(t["max_vertex_shader_const"], -1);
  c.maxVertexShader30InstructionSlots = i(t["max_vertex_shader30_instruction_slots"], -1);
  c.maxPixelShader30InstructionSlots = i(t["max_pixel_shader30_instruction_slots"], -1);
  c.vsNumTemps = i(t["vs20"]["num_temps"], -1);
  c.vsDynamicFlowDepth = i(t["vs20"]["dynamic_flow_control_depth"], -1);
  c.vsStaticFlowDepth = i(t["vs20"]["static_flow_control_depth"], -1);
  c.vsPredication = b(t["vs20"]["predication"]);
  c.psNumTemps = i(t["ps20"]["num_temps"], -1);
  c.psNumInstructionSlots = i(t["ps20"]["num_instruction_slots"], -1);
  c.psDynamicFlowDepth = i(t["ps20"]["dynamic_flow_control_depth"], -1);
  c.psStaticFlowDepth = i(t["ps20"]["static_flow_control_depth"], -1);
  c.psArbitrarySwizzle = b(t["ps20"]["arbitrary_swizzle"]);
  c.psPredication = b(t["ps20"]["predication"]);
  c.psGradients = b(t["ps20"]["gradient_instructions"]);
  c.psNoDependentReadLimit = b(t["ps20"]["no_dependent_read_limit"]);
  return c;
}

std::optional<Profile> ApplyCaps(const Profile& base, const Caps& c) {
  Profile p = base;
  p.card = c.name;
  bool sw = base.slots < 0;  // software profiles run on the CPU, whatever the card
  if (sw) return p;
  int want = (base.major << 4) | (base.major == 2 ? 0 : base.minor);
  if (!base.IsPixel()) {
    if (c.vertexShaderVersion < want) return std::nullopt;
    if (c.maxVertexShaderConst > 0) p.floatConsts = c.maxVertexShaderConst;
    if (base.major == 2 && base.tokenMinor == 1) {
      // vs_2_x / vs_2_a: the card's VS20Caps
      if (base.name == "vs_2_a" && (c.vsNumTemps < base.temps || !c.vsPredication || c.vsDynamicFlowDepth < 24)) return std::nullopt;
      if (c.vsNumTemps > 0) p.temps = c.vsNumTemps;
      p.predication = c.vsPredication;
      if (c.vsDynamicFlowDepth > 0) p.flow = 2, p.dynamicFlowDepth = c.vsDynamicFlowDepth;
    }
    if (base.major == 3 && c.maxVertexShader30InstructionSlots > 0) p.slots = c.maxVertexShader30InstructionSlots;
    return p;
  }
  if (c.pixelShaderVersion < want) return std::nullopt;
  if (base.major == 2 && base.tokenMinor == 1) {
    // ps_2_a and ps_2_b name fixed caps sets: the card must meet them; ps_2_x takes the card's caps
    if (base.name != "ps_2_x") {
      if (c.psNumTemps < base.temps || c.psNumInstructionSlots < base.slots) return std::nullopt;
      if ((base.arbitrarySwizzle && !c.psArbitrarySwizzle) || (base.predication && !c.psPredication) ||
          (base.gradients && !c.psGradients) || (base.dependentReadOrder < 0 && !c.psNoDependentReadLimit))
        return std::nullopt;
      return p;
    }
    if (c.psNumTemps > 0) p.temps = c.psNumTemps;
    if (c.psNumInstructionSlots > 0) p.slots = c.psNumInstructionSlots;
    p.arbitrarySwizzle = c.psArbitrarySwizzle;
    p.predication = c.psPredication;
    p.gradients = c.psGradients;
    p.dependentReadOrder = c.psNoDependentReadLimit ? -1 : 3;
    if (c.psStaticFlowDepth > 0) p.flow = 1, p.staticFlowDepth = c.psStaticFlowDepth, p.staticIfDepth = 24;
    if (c.psDynamicFlowDepth > 0) p.flow = 2, p.dynamicFlowDepth = c.psDynamicFlowDepth;
  }
  if (base.major == 3 && c.maxPixelShader30InstructionSlots > 0) p.slots = c.maxPixelShader30InstructionSlots;
  return p;
}

}  // namespace hlslc::profiles

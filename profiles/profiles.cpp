#include "profiles/profiles.h"

#include <algorithm>
#include <cstring>

namespace hlslc::profiles {

namespace {

struct Entry {
  const char* profile;
  const char* field;
  int value;
  const char* source;
};

constexpr Entry kEntries[] = {
#define P(prof, field, value, source) {#prof, #field, value, source},
#include "profiles/profiles.def"
#undef P
};

bool Set(Profile& p, std::string_view f, int v) {
  struct Field {
    const char* name;
    int Profile::*member;
  };
  static constexpr Field kInts[] = {
      {"major", &Profile::major}, {"minor", &Profile::minor}, {"tokenMinor", &Profile::tokenMinor},
      {"slots", &Profile::slots}, {"arithSlots", &Profile::arithSlots}, {"texSlots", &Profile::texSlots},
      {"phases", &Profile::phases}, {"temps", &Profile::temps}, {"floatConsts", &Profile::floatConsts},
      {"intConsts", &Profile::intConsts}, {"boolConsts", &Profile::boolConsts}, {"inputs", &Profile::inputs},
      {"texcoords", &Profile::texcoords}, {"samplers", &Profile::samplers}, {"colorOutputs", &Profile::colorOutputs},
      {"outputs", &Profile::outputs}, {"constReadPorts", &Profile::constReadPorts},
      {"inputReadPorts", &Profile::inputReadPorts}, {"tempReadPorts", &Profile::tempReadPorts},
      {"texReadPorts", &Profile::texReadPorts}, {"flow", &Profile::flow}, {"staticFlowDepth", &Profile::staticFlowDepth},
      {"dynamicFlowDepth", &Profile::dynamicFlowDepth}, {"staticIfDepth", &Profile::staticIfDepth},
      {"staticFlowCount", &Profile::staticFlowCount}, {"dependentReadOrder", &Profile::dependentReadOrder},
      {"tempRange", &Profile::tempRange}, {"constRange", &Profile::constRange}};
  for (const Field& x : kInts)
    if (f == x.name) {
      p.*x.member = v;
      return true;
    }
  if (f == "stage") p.stage = v ? isa::ShaderType::Pixel : isa::ShaderType::Vertex;
  else if (f == "arbitrarySwizzle") p.arbitrarySwizzle = v != 0;
  else if (f == "predication") p.predication = v != 0;
  else if (f == "gradients") p.gradients = v != 0;
  else return false;
  return true;
}

// Built once from the table; immutable afterwards (no mutable global state).
const std::vector<Profile>& Registry() {
  static const std::vector<Profile> kProfiles = [] {
    std::vector<Profile> out;
    for (const Entry& e : kEntries) {
      auto it = std::find_if(out.begin(), out.end(), [&](const Profile& p) { return p.name == e.profile; });
      if (it == out.end()) {
        out.push_back({});
        out.back().name = e.profile;
        it = out.end() - 1;
      }
      Set(*it, e.field, e.value);
    }
    return out;
  }();
  return kProfiles;
}

}  // namespace

std::span<const Profile> AllProfiles() { return Registry(); }

const Profile* FindProfile(std::string_view name) {
  for (const Profile& p : Registry())
    if (name == p.name) return &p;
  return nullptr;
}

std::string_view Source(std::string_view profile, std::string_view field) {
  for (const Entry& e : kEntries)
    if (profile == e.profile && field == e.field) return e.source;
  return {};
}

std::vector<std::pair<std::string, int>> Fields(const Profile& p) {
  std::vector<std::pair<std::string, int>> out;
  for (const Entry& e : kEntries)
    if (p.name == e.profile) out.push_back({e.field, e.value});
  return out;
}

FlowLimits FlowLimitsOf(const Profile& p) {
  FlowLimits l;
  l.loopDepth = p.flow >= 1 ? p.staticFlowDepth : 0;
  l.staticIfDepth = p.flow >= 1 ? p.staticIfDepth : 0;
  l.dynamicDepth = p.flow >= 2 ? p.dynamicFlowDepth : 0;
  l.staticFlowCount = p.staticFlowCount;
  return l;
}

FlowLimits FlowLimitsFor(isa::Version v) {
  FlowLimits out;
  bool any = false;
  auto widest = [](int a, int b) { return a < 0 || b < 0 ? -1 : std::max(a, b); };
  for (const Profile& p : Registry()) {
    if (p.Version().Token() != v.Token()) continue;  // the _sw profiles too: the VM runs their code
    FlowLimits l = FlowLimitsOf(p);
    if (!any) {
      out = l;
      any = true;
      continue;
    }
    out.loopDepth = std::max(out.loopDepth, l.loopDepth);
    out.dynamicDepth = std::max(out.dynamicDepth, l.dynamicDepth);
    out.staticIfDepth = widest(out.staticIfDepth, l.staticIfDepth);
    out.staticFlowCount = widest(out.staticFlowCount, l.staticFlowCount);
  }
  return out;
}

}  // namespace hlslc::profiles

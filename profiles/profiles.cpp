#include "profiles/profiles.h"

namespace hlslc::profiles {

namespace {
constexpr Profile kProfiles[] = {
#define PROFILE(n, st, ma, mi, tmi, sl, ar, tx, te, fc, ic, bc, in, tc, sa, cp, vp, sw, pr, fl, gr) \
  {#n, isa::ShaderType::st, ma, mi, tmi, sl, ar, tx, te, fc, ic, bc, in, tc, sa, cp, vp, sw != 0, pr != 0, fl, gr != 0},
#include "profiles/profiles.def"
#undef PROFILE
};
}  // namespace

std::span<const Profile> AllProfiles() { return kProfiles; }

const Profile* FindProfile(std::string_view name) {
  for (const Profile& p : kProfiles)
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace hlslc::profiles

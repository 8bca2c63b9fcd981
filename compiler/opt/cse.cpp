// Common subexpression elimination over the straight-line SSA list (values are pure). One hash-table lookup
// per instruction; constants compare by bit pattern (so -0 and +0, or two NaNs, are distinct values).
#include <algorithm>
#include <cstring>
#include <unordered_map>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

struct Key {
  uint8_t op = 0, width = 0;
  std::array<uint32_t, 4> bits{};  // Const: the value's bits
  std::array<uint8_t, 4> swz{};    // Swizzle
  int param = 0, param2 = 0;
  // The arguments: up to 4 inline (every op but a wide compose), more in `more` (no allocation per key).
  uint32_t nargs = 0;
  std::array<ir::ValueId, 4> small{};
  std::vector<ir::ValueId> more;
  ir::ValueId Arg(size_t n) const { return nargs <= 4 ? small[n] : more[n]; }
  bool operator==(const Key& o) const {
    if (!(op == o.op && width == o.width && bits == o.bits && swz == o.swz && param == o.param && param2 == o.param2 &&
          nargs == o.nargs))
      return false;
    for (size_t n = 0; n < nargs; ++n)
      if (Arg(n) != o.Arg(n)) return false;
    return true;
  }
};

struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = 0x9E3779B97F4A7C15ull ^ (uint64_t(k.op) << 8 | k.width);
    auto mix = [&h](uint64_t v) {
      h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xFF51AFD7ED558CCDull;
    };
    for (uint32_t b : k.bits) mix(b);
    mix(uint64_t(k.swz[0]) | uint64_t(k.swz[1]) << 8 | uint64_t(k.swz[2]) << 16 | uint64_t(k.swz[3]) << 24);
    mix(uint64_t(uint32_t(k.param)) << 32 | uint32_t(k.param2));
    for (size_t n = 0; n < k.nargs; ++n) mix(k.Arg(n));
    return size_t(h ^ (h >> 29));
  }
};

}  // namespace

bool Cse(ir::Function& f, const PassContext&) {
  std::unordered_map<Key, ir::ValueId, KeyHash> seen;
  seen.reserve(f.insts.size());
  Forwarder fwd(f.insts.size());
  bool changed = false;
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    fwd.Resolve(in);
    if (!ir::HasValue(in.op)) continue;
    Key key;
    key.op = uint8_t(in.op);
    key.width = in.width;
    key.nargs = uint32_t(in.args.size());
    if (key.nargs <= 4) std::copy(in.args.begin(), in.args.end(), key.small.begin());
    else key.more = in.args;
    // add/mul/dot are commutative (min/max are not: min(-0, +0) is +0 but min(+0, -0) is -0, and a NaN
    // operand returns the other one only in the second position)
    if ((in.op == ir::Op::Add || in.op == ir::Op::Mul || in.op == ir::Op::Dot) && key.nargs == 2 && key.small[0] > key.small[1])
      std::swap(key.small[0], key.small[1]);
    if (in.op == ir::Op::Const) std::memcpy(key.bits.data(), in.f.data(), sizeof key.bits);
    if (in.op == ir::Op::Swizzle) key.swz = in.swz;
    key.param = in.param;
    key.param2 = in.param2;
    auto [it, inserted] = seen.emplace(std::move(key), ir::ValueId(i));
    if (inserted) continue;
    fwd.Replace(ir::ValueId(i), it->second);
    in.dead = true;
    changed = true;
  }
  fwd.Finish(f);
  return changed;
}

}  // namespace hlslc::opt

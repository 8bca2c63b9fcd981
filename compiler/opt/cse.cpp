// Common subexpression elimination over the straight-line SSA list (values are pure).
#include <map>
#include <tuple>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

bool Cse(ir::Function& f, const PassContext&) {
  using Key = std::tuple<int, int, std::vector<ir::ValueId>, std::array<float, 4>, std::array<uint8_t, 4>, int, int>;
  std::map<Key, ir::ValueId> seen;
  bool changed = false;
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead || !ir::HasValue(in.op)) continue;
    std::vector<ir::ValueId> args = in.args;
    // add/mul/min/max/dot are commutative
    if ((in.op == ir::Op::Add || in.op == ir::Op::Mul || in.op == ir::Op::Min || in.op == ir::Op::Max ||
         in.op == ir::Op::Dot) &&
        args.size() == 2 && args[0] > args[1])
      std::swap(args[0], args[1]);
    std::array<float, 4> fv = in.op == ir::Op::Const ? in.f : std::array<float, 4>{};
    std::array<uint8_t, 4> sv = in.op == ir::Op::Swizzle ? in.swz : std::array<uint8_t, 4>{};
    Key key{int(in.op), in.width, args, fv, sv, in.param, in.param2};
    auto [it, inserted] = seen.emplace(key, ir::ValueId(i));
    if (inserted) continue;
    ReplaceUses(f, ir::ValueId(i), it->second);
    in.dead = true;
    changed = true;
  }
  return changed;
}

}  // namespace hlslc::opt

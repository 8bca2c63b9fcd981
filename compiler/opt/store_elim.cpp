// Store elimination on structured IR (Load/Store variables, ir.h "VARIABLES"):
//   - a Store after a Break in the same block, before the block ends (or before the next marker), never runs;
//   - a Store of a value just Loaded from the same element of the same variable, with no Store to that variable
//     and no marker between them, writes what is already there (`store sum, load sum` before an if);
//   - a variable that is never Loaded: every Store to it is dead (a flag whose reads folded away);
//   - a variable only ever stored +0 (or never stored): every Load of it reads +0 and becomes that constant (the
//     "break taken" flag of a loop whose break became a real `break`).
// Each is exact: the values every Load sees are unchanged.
#include <cmath>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

bool StoreElim(ir::Function& f, const PassContext&) {
  bool changed = false;
  const size_t n = f.insts.size();
  auto kill = [&](size_t i) {
    f.insts[i].dead = true;
    changed = true;
  };
  // Stores after a Break, up to the end of its block (the next marker).
  for (size_t i = 0; i < n; ++i) {
    if (f.insts[i].dead || f.insts[i].op != ir::Op::Break) continue;
    for (size_t j = i + 1; j < n; ++j) {
      if (f.insts[j].dead) continue;
      if (ir::IsMarker(f.insts[j].op)) break;
      if (f.insts[j].op == ir::Op::Store) kill(j);
    }
  }
  // Stores of the value the element already holds.
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& st = f.insts[i];
    if (st.dead || st.op != ir::Op::Store || st.args.size() != 1) continue;
    const ir::Inst& ld = f.insts[st.args[0]];
    if (ld.op != ir::Op::Load || !ld.args.empty() || ld.param != st.param || ld.param2 != st.param2) continue;
    bool clean = true;
    for (size_t j = st.args[0] + 1; j < i && clean; ++j) {
      const ir::Inst& x = f.insts[j];
      if (x.dead) continue;
      clean = !ir::IsMarker(x.op) && !(x.op == ir::Op::Store && x.param == st.param);
    }
    if (clean) kill(i);
  }
  // Variables never read.
  std::vector<bool> read(f.vars.size(), false);
  for (const ir::Inst& in : f.insts)
    if (!in.dead && in.op == ir::Op::Load && size_t(in.param) < read.size()) read[size_t(in.param)] = true;
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (!in.dead && in.op == ir::Op::Store && size_t(in.param) < read.size() && !read[size_t(in.param)]) kill(i);
  }
  // Variables only ever stored +0: their Loads are constants.
  std::vector<bool> onlyZero(f.vars.size(), true);
  auto isZero = [&](ir::ValueId v) {
    const ir::Inst& c = f.insts[v];
    if (c.op != ir::Op::Const) return false;
    for (int k = 0; k < c.width; ++k)
      if (c.f[size_t(k)] != 0.0f || std::signbit(c.f[size_t(k)])) return false;
    return true;
  };
  for (const ir::Inst& in : f.insts)
    if (!in.dead && in.op == ir::Op::Store && size_t(in.param) < onlyZero.size() && !isZero(in.args[0]))
      onlyZero[size_t(in.param)] = false;
  for (ir::Inst& in : f.insts)
    if (!in.dead && in.op == ir::Op::Load && size_t(in.param) < onlyZero.size() && onlyZero[size_t(in.param)]) {
      in.op = ir::Op::Const;
      in.args.clear();
      in.f = {};
      in.param = in.param2 = 0;
      changed = true;
    }
  return changed;
}

}  // namespace hlslc::opt

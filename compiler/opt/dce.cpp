// Dead code elimination: everything not reachable from an output or a kill is removed.
#include "compiler/opt/pass.h"

namespace hlslc::opt {

bool Dce(ir::Function& f, const PassContext&) {
  std::vector<bool> live(f.insts.size(), false);
  for (size_t i = f.insts.size(); i-- > 0;) {
    const ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    if (!ir::HasValue(in.op)) live[i] = true;
    if (!live[i]) continue;
    for (ir::ValueId a : in.args) live[a] = true;
  }
  bool changed = false;
  for (size_t i = 0; i < f.insts.size(); ++i)
    if (!f.insts[i].dead && !live[i]) {
      f.insts[i].dead = true;
      changed = true;
    }
  return changed;
}

}  // namespace hlslc::opt

// Copy propagation: identity swizzles and one-part composes are copies; their users read the source directly.
#include "compiler/opt/pass.h"

namespace hlslc::opt {

bool CopyProp(ir::Function& f, const PassContext&) {
  bool changed = false;
  Forwarder fwd(f.insts.size());
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    fwd.Resolve(in);
    ir::ValueId src = 0;
    bool copy = false;
    if (in.op == ir::Op::Swizzle && f.insts[in.args[0]].width == in.width) {
      copy = true;
      for (int k = 0; k < in.width; ++k) copy = copy && in.swz[size_t(k)] == k;
      src = in.args[0];
    } else if (in.op == ir::Op::Compose && in.args.size() == 1) {
      copy = true;
      src = in.args[0];
    }
    if (!copy) continue;
    fwd.Replace(ir::ValueId(i), src);
    in.dead = true;
    changed = true;
  }
  fwd.Finish(f);
  return changed;
}

}  // namespace hlslc::opt

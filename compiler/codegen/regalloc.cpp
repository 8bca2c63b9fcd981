// Register allocation at component granularity: linear scan over live ranges in instruction order.
// Vectors keep identity placement (component k in .k: ps_2_0 has no arbitrary swizzle, and nrm/crs/texld
// need it); scalars take any free component, so four scalars can share one register (r0.w next to r0.xyz).
#include <fmt/format.h>

#include <algorithm>

#include "compiler/codegen/codegen.h"

namespace hlslc::codegen {

void AllocateRegisters(Selection& sel) {
  const size_t n = sel.vregs.size();
  std::vector<int> start(n, -1), end(n, -1);
  for (size_t i = 0; i < sel.code.size(); ++i) {
    const MInst& m = sel.code[i];
    int at = int(i);
    if (m.hasDst && !m.dst.isOutput) {
      uint32_t v = m.dst.id;
      if (start[v] < 0) start[v] = at;
      end[v] = std::max(end[v], at);
    }
    for (const Operand& s : m.srcs)
      if (s.kind == OperandKind::VReg) end[s.id] = std::max(end[s.id], m.dstNotSrc ? at + 1 : at);
  }
  std::vector<uint32_t> order;
  for (uint32_t v = 0; v < n; ++v)
    if (start[v] >= 0) order.push_back(v);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return start[a] < start[b]; });
  struct Slot {
    int def = -1, end = -1;
  };
  std::vector<std::array<Slot, 4>> regs;
  // Registers some values must live in (ps_1_x: r0 holds the colour, texld r<stage>): others keep out of the way.
  struct Fixed {
    int reg, start, end;
  };
  std::vector<Fixed> fixed;
  for (uint32_t v : order)
    if (sel.vregs[v].fixedReg >= 0) fixed.push_back({sel.vregs[v].fixedReg, start[v], end[v]});
  auto clashesWithFixed = [&](int r, int s, int e, uint32_t self) {
    for (const Fixed& f : fixed)
      if (f.reg == r && !(e < f.start || (e == f.start && s < f.start) || f.end < s || (f.end == s && f.start < s)))
        return sel.vregs[self].fixedReg != r;
    return false;
  };
  auto free = [&](int r, int c, int s) {
    if (size_t(r) >= regs.size()) return true;
    const Slot& slot = regs[size_t(r)][size_t(c)];
    return slot.end < s || (slot.end == s && slot.def < s);
  };
  int maxReg = -1;
  for (uint32_t v : order) {
    VReg& vr = sel.vregs[v];
    int s = start[v];
    if (vr.fixedReg >= 0) {
      int r = vr.fixedReg;
      if (size_t(r) >= regs.size()) regs.resize(size_t(r) + 1);
      for (int c = 0; c < 4; ++c) regs[size_t(r)][size_t(c)] = {s, end[v]};
      vr.reg = r;
      vr.comp = 0;
      maxReg = std::max(maxReg, r);
      continue;
    }
    for (int r = 0;; ++r) {
      if (clashesWithFixed(r, s, end[v], v)) continue;
      int comp = -1;
      if (vr.vector) {
        bool ok = true;
        for (int c = 0; c < vr.width; ++c) ok = ok && free(r, c, s);
        if (!ok) continue;
      } else {
        for (int c = 3; c >= 0 && comp < 0; --c)
          if (free(r, c, s)) comp = c;
        if (comp < 0) continue;
      }
      if (size_t(r) >= regs.size()) regs.resize(size_t(r) + 1);
      if (vr.vector) {
        for (int c = 0; c < vr.width; ++c) regs[size_t(r)][size_t(c)] = {s, end[v]};
        vr.comp = 0;
      } else {
        regs[size_t(r)][size_t(comp)] = {s, end[v]};
        vr.comp = comp;
      }
      vr.reg = r;
      maxReg = std::max(maxReg, r);
      break;
    }
  }
  sel.tempsUsed = maxReg + 1;
}

}  // namespace hlslc::codegen

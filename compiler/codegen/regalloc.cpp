// Register allocation at component granularity: linear scan over live ranges in instruction order.
// Vectors keep identity placement (component k in .k: ps_2_0 has no arbitrary swizzle, and nrm/crs/texld
// need it); scalars take any free component, so four scalars can share one register (r0.w next to r0.xyz).
// Structured flow control: the code is in program order with if/else/endif and rep/loop blocks, so a range from
// the first write to the last read covers every if/else merge; a loop's back edge is the one place a value flows
// backwards: a value defined before a loop and read inside it stays live to the loop's end, and a variable
// (written in several places) referenced inside a loop is live through the whole loop.
// Profiles that limit dependent reads (ps_2_0): texture coordinates and texture results avoid registers that a deeper texture read
// tainted, so five independent taps stay first-order reads under the checker's register-level rule.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <queue>
#include <tuple>

#include "compiler/codegen/codegen.h"

namespace hlslc::codegen {

namespace {

// Dependent texture reads as the profile checker counts them (profiles/check.cpp: per component, by what was
// last written there). `order[v]` is the order the value v has by data dependence (-1: no texture read feeds
// it; a texld: 1 + its coordinate's order, at least 1 for a temporary coordinate, 0 for t#), `feedsTex[v]`
// whether v flows into a texture coordinate. The allocator keeps an order-0 read that feeds a coordinate out of
// registers written before (where it would become first order).
struct DependentReads {
  std::vector<int> order;
  std::vector<bool> feedsTex, isTex;
};

bool IsTextureRead(isa::Opcode op) {
  const isa::OpInfo* info = isa::FindOp(uint16_t(op));
  return info && info->kind == isa::OpKind::Texture && op != isa::Opcode::Texkill;
}

DependentReads MeasureDependentReads(const Selection& sel) {
  const size_t n = sel.vregs.size();
  DependentReads d{std::vector<int>(n, -1), std::vector<bool>(n, false), std::vector<bool>(n, false)};
  auto defines = [](const MInst& m) { return m.hasDst && !m.dst.isOutput && !m.dst.isFixed; };
  for (const MInst& m : sel.code) {
    if (!defines(m)) continue;
    int o = -1;
    if (IsTextureRead(m.op) && !m.srcs.empty()) {
      const Operand& c = m.srcs[0];
      o = c.kind == OperandKind::VReg ? std::max(1, d.order[c.id] + 1) : 0;
      d.isTex[m.dst.id] = true;
    } else {
      for (const Operand& s : m.srcs)
        if (s.kind == OperandKind::VReg) o = std::max(o, d.order[s.id]);
    }
    d.order[m.dst.id] = std::max(d.order[m.dst.id], o);
  }
  // feedsTex: backwards from the coordinates, to a fixed point (variables are written in several places).
  for (const MInst& m : sel.code)
    if (IsTextureRead(m.op) && !m.srcs.empty() && m.srcs[0].kind == OperandKind::VReg) d.feedsTex[m.srcs[0].id] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = sel.code.size(); i-- > 0;) {
      const MInst& m = sel.code[i];
      if (!defines(m) || !d.feedsTex[m.dst.id] || IsTextureRead(m.op)) continue;
      for (const Operand& s : m.srcs)
        if (s.kind == OperandKind::VReg && !d.feedsTex[s.id]) d.feedsTex[s.id] = changed = true;
    }
  }
  return d;
}

// A set of register numbers with std::set's ascending order, as bits: insert and erase are O(1), and finding the
// next member scans a summary word per 4096 registers, then one word (a std::set allocated a node per insert).
class RegSet {
 public:
  void Insert(int r) {
    size_t w = size_t(r) >> 6;
    if (w >= words_.size()) {
      words_.resize(w + 1, 0);
      summary_.resize((words_.size() + 63) >> 6, 0);
    }
    words_[w] |= uint64_t(1) << (r & 63);
    summary_[w >> 6] |= uint64_t(1) << (w & 63);
  }
  void Erase(int r) {
    size_t w = size_t(r) >> 6;
    if (w >= words_.size()) return;
    words_[w] &= ~(uint64_t(1) << (r & 63));
    if (!words_[w]) summary_[w >> 6] &= ~(uint64_t(1) << (w & 63));
  }
  // The smallest member >= from, or -1.
  int Next(int from) const {
    size_t w = size_t(from) >> 6;
    if (w >= words_.size()) return -1;
    uint64_t bits = words_[w] & (~uint64_t(0) << (from & 63));
    if (bits) return int(w * 64 + size_t(std::countr_zero(bits)));
    // the next non-empty word after w, through the summary
    size_t s = (w + 1) >> 6;
    if (s >= summary_.size()) return -1;
    uint64_t sum = (w + 1) & 63 ? summary_[s] & (~uint64_t(0) << ((w + 1) & 63)) : summary_[s];
    while (!sum) {
      if (++s >= summary_.size()) return -1;
      sum = summary_[s];
    }
    size_t nw = s * 64 + size_t(std::countr_zero(sum));
    return int(nw * 64 + size_t(std::countr_zero(words_[nw])));
  }

 private:
  std::vector<uint64_t> words_, summary_;
};

}  // namespace

void AllocateRegisters(Selection& sel) {
  const size_t n = sel.vregs.size();
  std::vector<int> start(n, -1), end(n, -1);
  for (size_t i = 0; i < sel.code.size(); ++i) {
    const MInst& m = sel.code[i];
    int at = int(i);
    // A fixed destination is a physical register, never a temporary: a0 (mova, vs_1_1 mov), p0 (setp) and the
    // t# that ps_1_x texcoord/tex write (its id is the register number: texcoord t2 with fewer than three
    // temporaries overflowed these tables, found by fuzz_compile).
    if (m.hasDst && !m.dst.isOutput && !m.dst.isFixed) {
      uint32_t v = m.dst.id;
      if (start[v] < 0) start[v] = at;
      end[v] = std::max(end[v], at);
    }
    for (const Operand& s : m.srcs)
      if (s.kind == OperandKind::VReg) end[s.id] = std::max(end[s.id], m.dstNotSrc ? at + 1 : at);
  }
  // Loops: [rep/loop, endrep/endloop] positions, then the back-edge extension.
  std::vector<std::pair<int, int>> loops;
  {
    std::vector<int> open;
    for (size_t i = 0; i < sel.code.size(); ++i) {
      isa::Opcode op = sel.code[i].op;
      if (op == isa::Opcode::Rep || op == isa::Opcode::Loop) open.push_back(int(i));
      if ((op == isa::Opcode::Endrep || op == isa::Opcode::Endloop) && !open.empty()) {
        loops.push_back({open.back(), int(i)});
        open.pop_back();
      }
    }
  }
  if (!loops.empty()) {
    std::vector<std::vector<int>> refs(n);  // positions each register is referenced at
    for (size_t i = 0; i < sel.code.size(); ++i) {
      const MInst& m = sel.code[i];
      if (m.hasDst && !m.dst.isOutput && !m.dst.isFixed) refs[m.dst.id].push_back(int(i));
      for (const Operand& s : m.srcs)
        if (s.kind == OperandKind::VReg) refs[s.id].push_back(int(i));
    }
    for (uint32_t v = 0; v < n; ++v) {
      if (start[v] < 0) continue;
      for (auto [ls, le] : loops) {
        bool inside = false;
        for (int r : refs[v]) inside = inside || (r > ls && r < le);
        if (!inside) continue;
        if (sel.vregs[v].variable) {
          start[v] = std::min(start[v], ls);
          end[v] = std::max(end[v], le);
        } else if (start[v] < ls) {
          end[v] = std::max(end[v], le);
        }
      }
    }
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
  // A component is free for a value starting at s when its occupant ends before s (or at s, defined earlier).
  // Values are placed in order of start, so a component that is free stays free until it is taken again: the
  // occupied components wait in a heap ordered by (end, def) and are released as s passes them, and the
  // registers are indexed by what they can take (any free component; components 0..w-1 free), so first-fit is
  // a lookup instead of a scan over every register.
  struct Busy {
    int end, def, reg, comp;
    bool operator>(const Busy& o) const { return std::tie(end, def, reg, comp) > std::tie(o.end, o.def, o.reg, o.comp); }
  };
  std::priority_queue<Busy, std::vector<Busy>, std::greater<Busy>> busy;
  std::vector<uint8_t> freeMask;             // per register: components free
  RegSet anyFree, prefixFree[5];             // prefixFree[w]: components 0..w-1 free
  // Register r's free components become m: r joins or leaves only the indexes whose test changes.
  auto setMask = [&](int r, uint8_t m) {
    const uint8_t was = freeMask[size_t(r)];
    freeMask[size_t(r)] = m;
    auto update = [&](RegSet& set, bool before, bool now) {
      if (before == now) return;
      if (now) set.Insert(r);
      else set.Erase(r);
    };
    update(anyFree, was != 0, m != 0);
    for (int w = 1; w <= 4; ++w) {
      const int all = (1 << w) - 1;
      update(prefixFree[w], (was & all) == all, (m & all) == all);
    }
  };
  auto ensure = [&](int r) {
    while (regs.size() <= size_t(r)) {
      regs.emplace_back();
      freeMask.push_back(0xF);
      const int added = int(regs.size() - 1);
      anyFree.Insert(added);
      for (int w = 1; w <= 4; ++w) prefixFree[w].Insert(added);
    }
  };
  auto occupy = [&](int r, int c, int s, int e) {
    ensure(r);
    regs[size_t(r)][size_t(c)] = {s, e};
    setMask(r, uint8_t(freeMask[size_t(r)] & ~(1 << c)));
    busy.push({e, s, r, c});
  };
  auto release = [&](int s) {
    while (!busy.empty() && (busy.top().end < s || (busy.top().end == s && busy.top().def < s))) {
      Busy b = busy.top();
      busy.pop();
      const Slot& slot = regs[size_t(b.reg)][size_t(b.comp)];
      if (slot.def != b.def || slot.end != b.end) continue;  // taken again since (a fixed register)
      setMask(b.reg, uint8_t(freeMask[size_t(b.reg)] | (1 << b.comp)));
    }
  };
  // Dependent reads (ps_2_0, ps_2_x without the caps bit), in the checker's terms (profiles/check.cpp): a
  // component's order is that of the value last written there, so placement raises an order in one case only:
  // a texld into a register written before is at least first order ("dst was previously written"). A read of
  // order 0 (from t#) whose result feeds a coordinate therefore goes to a register not written before.
  DependentReads dep;
  if (sel.registerLevelDependentReads) dep = MeasureDependentReads(sel);
  std::vector<bool> everWritten;
  auto taintAllows = [&](int r, uint32_t v) {
    if (!sel.registerLevelDependentReads || !dep.isTex[v] || dep.order[v] != 0 || !dep.feedsTex[v]) return true;
    return size_t(r) >= everWritten.size() || !everWritten[size_t(r)];
  };
  auto placed = [&](int r, uint32_t) {
    if (!sel.registerLevelDependentReads) return;
    if (everWritten.size() <= size_t(r)) everWritten.resize(size_t(r) + 1, false);
    everWritten[size_t(r)] = true;
  };
  int maxReg = -1;
  for (uint32_t v : order) {
    VReg& vr = sel.vregs[v];
    int s = start[v];
    release(s);
    if (vr.fixedReg >= 0) {
      int r = vr.fixedReg;
      for (int c = 0; c < 4; ++c) occupy(r, c, s, end[v]);
      vr.reg = r;
      vr.comp = 0;
      maxReg = std::max(maxReg, r);
      placed(r, v);
      continue;
    }
    const RegSet& candidates = vr.vector ? prefixFree[std::clamp<int>(vr.width, 1, 4)] : anyFree;
    int r = -1;
    for (int c = candidates.Next(0); c >= 0; c = candidates.Next(c + 1))
      if (!clashesWithFixed(c, s, end[v], v) && taintAllows(c, v)) {
        r = c;
        break;
      }
    if (r < 0)
      for (r = int(regs.size()); clashesWithFixed(r, s, end[v], v); ++r) {
      }
    ensure(r);
    if (vr.vector) {
      for (int c = 0; c < vr.width; ++c) occupy(r, c, s, end[v]);
      vr.comp = 0;
    } else {
      int comp = 3;
      while (!(freeMask[size_t(r)] & (1 << comp))) --comp;
      occupy(r, comp, s, end[v]);
      vr.comp = comp;
    }
    vr.reg = r;
    maxReg = std::max(maxReg, r);
    placed(r, v);
  }
  sel.tempsUsed = maxReg + 1;
}

}  // namespace hlslc::codegen

// flatten: every If that does not stay flow control (FlowHint::Flatten, or every If where the target has no flow
// control) becomes straight-line code, as the front end's journal merge did before (docs/architecture.md
// "Flattened control flow"). Both branches run; each variable element a branch stores is merged after the If with
// one select on the If's 0/1 condition, lrp(c, then, else) (select-fold makes it a cmp from ps_2_0), component by
// component where only some components differ, one vector lrp where all four do; a Kill inside runs only where the
// branch would: discard's -1 becomes -C, clip(x)'s x becomes x * C, with C the conjunction of the enclosing
// flattened conditions (1 - c in an else). The merge rules of the exit flags ($brk, $cont, $retf, 0/1 and only
// ever set): a flag set to 1 in a branch merges as max(c, flag); in a guard (an If on 1 - flag, the only exit
// flag that may be set) the flag and the values a later guard of the same flag already merged keep their
// branch values.
//
// Memory stays exact: the Stores inside the flattened blocks stay where they are (unconditional now), the value
// each element had before the If is stored back before the else-block, and the merged value after it. A Load of
// an element whose value the walk knows (the last value stored or loaded in straight-line code) reads that value,
// so the merges see SSA values; Promote (mem2reg) removes the rest of the Loads and Stores in straight-line code.
// Ifs and Loops that stay flow control are kept; the walk forgets what a kept construct may change.
#include <algorithm>
#include <cstring>
#include <map>
#include <string>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

using ir::Op;
using ir::ValueId;
constexpr ValueId kNone = ~ValueId(0);

using C = ir::CompRef;  // one component of a value

bool IsFlagName(const std::string& n) {
  return n.rfind("$brk", 0) == 0 || n.rfind("$cont", 0) == 0 || n.rfind("$retf", 0) == 0;
}

class Flattener {
 public:
  Flattener(ir::Function& f, const PassContext& ctx) : f_(f), ctx_(ctx), bm_(ir::MapBlocks(f)) {
    g_.stage = f.stage;
    g_.vars = f.vars;
    g_.loops = f.loops;
    g_.uniforms = f.uniforms;
    g_.inputs = f.inputs;
    g_.outputs = f.outputs;
    map_.assign(f.insts.size(), kNone);
    known_.resize(f.vars.size());
    pending_.resize(f.vars.size());
    for (size_t v = 0; v < f.vars.size(); ++v) {
      known_[v].assign(size_t(std::max(f.vars[v].elements, 1)), kNone);
      pending_[v].assign(known_[v].size(), kNoStore);
    }
    g_.insts.reserve(f.insts.size() + f.insts.size() / 4);
  }
  void Run();
  // Stores after the last kept marker that nothing reads before the end: nothing can read them.
  void DropUnread() {
    for (auto& p : pending_)
      for (size_t at : p)
        if (at != kNoStore) g_.insts[at].dead = true;
  }
  std::vector<ir::Inst> Take() { return std::move(g_.insts); }

 private:
  using Known = std::vector<std::vector<ValueId>>;
  struct Key {
    int var, elem;
    bool operator<(const Key& o) const { return var != o.var ? var < o.var : elem < o.elem; }
    bool operator==(const Key& o) const { return var == o.var && elem == o.elem; }
  };
  enum class Kind { Flat, ConstThen, KeptIf, Loop };
  struct Region {
    Kind kind = Kind::Flat;
    bool inElse = false, hasElse = false;
    ValueId cond = kNone, conj = kNone, conjElse = kNone;
    size_t start = 0;        // output size at the If (values created inside have ids >= start)
    int monotone = -1;       // a guard on 1 - flag: the flag variable
    std::vector<Key> writes; // the elements stored inside (Flat), or inside the loop (Loop)
    Known before, thenEnd;
  };

  ValueId Emit(ir::Inst in) { return b_.Add(std::move(in)); }
  void Push(ir::Inst in) { g_.insts.push_back(std::move(in)); }
  ValueId Op1(Op op, ValueId a, int w, const SourceLoc& loc) { return b_.Unary(op, a, w, loc); }
  ValueId EnsureKnown(const Key& k, const SourceLoc& loc);
  void StoreTo(const Key& k, ValueId v, const SourceLoc& loc);
  std::vector<Key> WritesIn(size_t from, size_t to, bool* breaks);
  ValueId CurrentConj() const;
  C Underlying(C c) const;
  ValueId Materialize(const std::vector<C>& comps, const SourceLoc& loc);
  ValueId Merge(const Key& k, ValueId t, ValueId e, const Region& r, const SourceLoc& loc);
  bool Flattens(const ir::Inst& in) const {
    return !ctx_.target.keepFlowControl || in.param == int(ir::FlowHint::Flatten);
  }

  ir::Function& f_;
  const PassContext& ctx_;
  ir::BlockMap bm_;
  std::vector<std::vector<Key>> regionWrites_;  // per If/Loop marker (WritesIn)
  std::vector<bool> regionBreaks_;
  ir::Function g_;
  ir::Builder b_{g_};
  std::vector<ValueId> map_;
  Known known_;
  // per element, the Store no Load has read yet in the current straight-line stretch (a later Store makes it dead)
  std::vector<std::vector<size_t>> pending_;
  static constexpr size_t kNoStore = ~size_t(0);
  void Observed() {  // a kept marker: another path may read what was stored
    for (auto& p : pending_) std::fill(p.begin(), p.end(), kNoStore);
  }
  std::vector<Region> stack_;
  std::map<ValueId, int> aliveOf_;  // guard condition 1 - flag -> the flag variable
};

ValueId Flattener::EnsureKnown(const Key& k, const SourceLoc& loc) {
  ValueId& slot = known_[size_t(k.var)][size_t(k.elem)];
  if (slot != kNone) return slot;
  const ir::VarInfo& vi = g_.vars[size_t(k.var)];
  ir::Inst ld;
  ld.op = Op::Load;
  ld.width = vi.width;
  ld.param = k.var;
  ld.param2 = k.elem;
  ld.partial = vi.partial;
  ld.kind = vi.kind;
  ld.loc = loc;
  Push(std::move(ld));
  slot = ValueId(g_.insts.size() - 1);
  pending_[size_t(k.var)][size_t(k.elem)] = kNoStore;
  return slot;
}

void Flattener::StoreTo(const Key& k, ValueId v, const SourceLoc& loc) {
  ValueId& slot = known_[size_t(k.var)][size_t(k.elem)];
  if (slot == v) return;  // the element holds it already
  size_t& prev = pending_[size_t(k.var)][size_t(k.elem)];
  if (prev != kNoStore) g_.insts[prev].dead = true;  // overwritten before anything could read it
  ir::Inst st;
  st.op = Op::Store;
  st.width = g_.vars[size_t(k.var)].width;
  st.args = {v};
  st.param = k.var;
  st.param2 = k.elem;
  st.loc = loc;
  Push(std::move(st));
  prev = g_.insts.size() - 1;
  slot = v;
}

// The elements stored between `from` and `to` (input indices); *breaks: a Break/BreakIf leaves a loop that
// encloses the range (such a block cannot be flattened).
// The elements stored between an If or Loop marker and its end, and whether a Break/BreakIf that is not inside a
// nested loop lies there: computed for every marker in one walk on first use (asking per marker, each scan to
// its end, was quadratic in the nesting: a loop with thousands of `if (c) break;` guards nests that deep).
std::vector<Flattener::Key> Flattener::WritesIn(size_t from, size_t, bool* breaks) {
  if (regionWrites_.empty()) {
    regionWrites_.assign(f_.insts.size(), {});
    regionBreaks_.assign(f_.insts.size(), false);
    struct Open {
      size_t marker;
      bool loop, breaks = false;
      std::vector<Key> keys;
    };
    std::vector<Open> open;
    for (size_t i = 0; i < f_.insts.size(); ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead) continue;
      if (in.op == Op::If || in.op == Op::Loop) {
        open.push_back({i, in.op == Op::Loop, false, {}});
      } else if ((in.op == Op::EndIf || in.op == Op::EndLoop) && !open.empty()) {
        Open o = std::move(open.back());
        open.pop_back();
        std::sort(o.keys.begin(), o.keys.end());
        o.keys.erase(std::unique(o.keys.begin(), o.keys.end()), o.keys.end());
        if (!open.empty()) {
          open.back().keys.insert(open.back().keys.end(), o.keys.begin(), o.keys.end());
          if (!o.loop && o.breaks) open.back().breaks = true;
        }
        regionBreaks_[o.marker] = o.breaks;
        regionWrites_[o.marker] = std::move(o.keys);
      } else if ((in.op == Op::Break || in.op == Op::BreakIf) && !open.empty()) {
        open.back().breaks = true;
      } else if (in.op == Op::Store && !open.empty()) {
        if (in.args.size() > 1) {
          for (int e = 0; e < f_.vars[size_t(in.param)].elements; ++e) open.back().keys.push_back({in.param, e});
        } else {
          open.back().keys.push_back({in.param, in.param2});
        }
      }
    }
  }
  const size_t marker = from - 1;  // callers pass the marker's successor
  if (breaks && regionBreaks_[marker]) *breaks = true;
  return regionWrites_[marker];
}

ValueId Flattener::CurrentConj() const {
  for (auto it = stack_.rbegin(); it != stack_.rend(); ++it)
    if (it->kind == Kind::Flat) return it->inElse ? it->conjElse : it->conj;
  return kNone;
}

C Flattener::Underlying(C c) const {
  for (;;) {
    const ir::Inst& in = g_.insts[c.id];
    if (in.op == Op::Swizzle) {
      c = {in.args[0], in.swz[c.c]};
    } else if (in.op == Op::Compose) {
      int k = c.c;
      size_t a = 0;
      while (a < in.args.size() && k >= g_.insts[in.args[a]].width) k -= g_.insts[in.args[a]].width, ++a;
      if (a == in.args.size()) return c;
      c = {in.args[a], uint8_t(k)};
    } else {
      if (in.width == 1) c.c = 0;
      return c;
    }
  }
}

ValueId Flattener::Materialize(const std::vector<C>& comps, const SourceLoc& loc) { return b_.Gather(comps, loc); }

// The value of element `k` after the If: `t` where the branch ran (the then-block's value), else `e`.
ValueId Flattener::Merge(const Key& k, ValueId t, ValueId e, const Region& r, const SourceLoc& loc) {
  if (t == e) return e;
  const ir::VarInfo& vi = g_.vars[size_t(k.var)];
  const int w = vi.width;
  const ValueId c = r.cond;
  const bool flag = IsFlagName(vi.name);
  if (!r.hasElse && r.monotone == k.var) return t;  // the guard's own flag: where c is 0 it is 1 on both sides
  if (flag && w == 1 && g_.insts[t].op == Op::Const && g_.insts[t].f[0] == 1)
    return b_.Binary(Op::Max, c, e, 1, loc);  // lrp(c, 1, f) = max(c, f) for 0/1 values: one slot, lrp is two
  std::vector<C> tc(static_cast<size_t>(w)), ec(static_cast<size_t>(w));
  for (int q = 0; q < w; ++q) {
    tc[size_t(q)] = Underlying({t, uint8_t(g_.insts[t].width == 1 ? 0 : q)});
    ec[size_t(q)] = Underlying({e, uint8_t(g_.insts[e].width == 1 ? 0 : q)});
  }
  // equal: the same component, or two literals with the same bits (lrp(c, 0, 0) is 0)
  auto same = [&](C a, C b) {
    if (a == b) return true;
    const ir::Inst& x = g_.insts[a.id];
    const ir::Inst& y = g_.insts[b.id];
    return x.op == Op::Const && y.op == Op::Const && std::memcmp(&x.f[a.c], &y.f[b.c], sizeof(float)) == 0;
  };
  if (r.monotone >= 0 && !r.hasElse) {
    // then = lrp/mad(alive', d, else) with alive' a later "1 - flag" guard inside this one: already merged
    bool merged = true;
    for (int q = 0; q < w && merged; ++q) {
      if (same(tc[size_t(q)], ec[size_t(q)])) continue;
      const ir::Inst& ti = g_.insts[tc[size_t(q)].id];
      merged = (ti.op == Op::Mad || ti.op == Op::Lrp) && ti.args[0] >= r.start;
      if (!merged) break;
      auto it = aliveOf_.find(ti.args[0]);
      ValueId ev = ti.args[2];
      merged = it != aliveOf_.end() && it->second == r.monotone &&
               Underlying({ev, uint8_t(g_.insts[ev].width == 1 ? 0 : tc[size_t(q)].c)}) == ec[size_t(q)];
    }
    if (merged) return t;
  }
  std::vector<size_t> diff;
  size_t differ = 0;
  for (size_t q = 0; q < size_t(w); ++q) {
    if (!(tc[q] == ec[q])) diff.push_back(q);
    if (!same(tc[q], ec[q])) ++differ;
  }
  if (differ == 0) return e;
  // one vector lrp when the four components of a 4-wide element all differ in value, or when both sides are
  // whole 4-wide values (nothing to compose: one instruction however many components differ; the IR's Loads and
  // Stores do not keep a literal's identity the way the front end's variables did, so "written" cannot be told
  // from "unchanged" for a literal). Otherwise one per scalar (a narrower vector lrp could end up at an offset
  // inside a later compose, which needs a swizzle ps_2_0 lacks).
  auto whole = [&](const std::vector<C>& v) {
    for (size_t q = 0; q < v.size(); ++q)
      if (v[q].id != v[0].id || v[q].c != q) return false;
    return g_.insts[v[0].id].width == 4;
  };
  size_t group = w == 4 && diff.size() == 4 && (differ == 4 || (whole(tc) && whole(ec))) ? 4 : 1;
  if (group == 1)
    diff.erase(std::remove_if(diff.begin(), diff.end(), [&](size_t q) { return same(tc[q], ec[q]); }), diff.end());
  std::vector<C> res = ec;
  for (size_t gi = 0; gi < diff.size(); gi += group) {
    size_t n = std::min(group, diff.size() - gi);
    std::vector<C> tv, ev;
    for (size_t j = 0; j < n; ++j) {
      tv.push_back(tc[diff[gi + j]]);
      ev.push_back(ec[diff[gi + j]]);
    }
    // an accumulation (then = else + d, as in r.x += 1): mad(c, d, else), exactly the then value where c is 1
    std::vector<C> dc;
    for (size_t j = 0; j < n; ++j) {
      const ir::Inst& ti = g_.insts[tv[j].id];
      if (ti.op != Op::Add) break;
      auto argComp = [&](int a) {
        ValueId av = ti.args[size_t(a)];
        return Underlying({av, uint8_t(g_.insts[av].width == 1 ? 0 : tv[j].c)});
      };
      auto raw = [&](int a) {
        ValueId av = ti.args[size_t(a)];
        return C{av, uint8_t(g_.insts[av].width == 1 ? 0 : tv[j].c)};
      };
      if (argComp(0) == ev[j]) dc.push_back(raw(1));
      else if (argComp(1) == ev[j]) dc.push_back(raw(0));
      else break;
    }
    // ... unless the else value is zero: then the then value is d (0 + d folds to d, up to the sign of zero, as
    // const-fold's x + 0), and lrp(c, d, 0) is one select (select-fold's cmp) where the mad needs c's 0/1 first
    bool zeroElse = true;
    for (const C& q : ev)
      zeroElse = zeroElse && g_.insts[q.id].op == Op::Const && g_.insts[q.id].f[q.c] == 0.0f;
    ValueId ee = Materialize(ev, loc);
    ValueId m = dc.size() == n && !zeroElse ? b_.Ternary(Op::Mad, c, Materialize(dc, loc), ee, int(n), loc)
                : dc.size() == n            ? b_.Ternary(Op::Lrp, c, Materialize(dc, loc), ee, int(n), loc)
                                            : b_.Ternary(Op::Lrp, c, Materialize(tv, loc), ee, int(n), loc);
    if (vi.partial && g_.insts[m].op != Op::Const) g_.insts[m].partial = true;
    for (size_t j = 0; j < n; ++j) res[diff[gi + j]] = {m, uint8_t(n == 1 ? 0 : j)};
  }
  return Materialize(res, loc);
}

void Flattener::Run() {
  const size_t n = f_.insts.size();
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& src = f_.insts[i];
    if (src.dead) continue;
    ir::Inst in = src;
    for (ValueId& a : in.args) a = map_[a];
    switch (in.op) {
      case Op::If: {
        int endIf = bm_.match[i], elseAt = bm_.elseOf[i];
        bool breaks = false;
        std::vector<Key> writes = Flattens(in) ? WritesIn(i + 1, size_t(endIf), &breaks) : std::vector<Key>{};
        if (!Flattens(in) || breaks) {
          Region r;
          r.kind = Kind::KeptIf;
          r.before = known_;
          stack_.push_back(std::move(r));
          Observed();
          Push(std::move(in));
          continue;
        }
        const ir::Inst& ci = g_.insts[in.args[0]];
        if (ci.op == Op::Const) {  // a constant condition picks its block
          if (ci.f[0] != 0) {
            Region r;
            r.kind = Kind::ConstThen;
            stack_.push_back(std::move(r));
          } else {
            i = size_t(elseAt >= 0 ? elseAt : endIf);  // the else-block runs as it is, its Else/EndIf skipped
            if (elseAt >= 0) {
              Region r;
              r.kind = Kind::ConstThen;
              r.inElse = true;
              stack_.push_back(std::move(r));
            }
          }
          continue;
        }
        Region r;
        r.kind = Kind::Flat;
        r.cond = in.args[0];
        r.hasElse = elseAt >= 0;
        r.writes = std::move(writes);
        for (const Key& k : r.writes) EnsureKnown(k, in.loc);
        ValueId outer = CurrentConj();
        r.conj = outer == kNone ? r.cond : b_.Binary(Op::Mul, outer, r.cond, 1, in.loc);
        // a guard: 1 - flag, flag the current value of an exit flag
        const ir::Inst& cd = g_.insts[r.cond];
        if (cd.op == Op::Add && cd.width == 1) {
          for (int s = 0; s < 2 && r.monotone < 0; ++s) {
            ValueId one = cd.args[size_t(s)], neg = cd.args[size_t(1 - s)];
            if (!IsSplat(g_, one, 1) || g_.insts[neg].op != Op::Neg) continue;
            ValueId x = g_.insts[neg].args[0];
            for (size_t v = 0; v < g_.vars.size(); ++v)
              if (IsFlagName(g_.vars[v].name) && g_.vars[v].width == 1 && known_[v][0] == x &&
                  g_.insts[x].op != Op::Const)
                r.monotone = int(v);
          }
          if (r.monotone >= 0) aliveOf_[r.cond] = r.monotone;
        }
        r.before = known_;
        r.start = g_.insts.size();
        stack_.push_back(std::move(r));
        continue;
      }
      case Op::Else: {
        Region& r = stack_.back();
        if (r.kind == Kind::ConstThen) {  // the then-block ran; the else-block cannot
          i = size_t(bm_.match[i]);
          stack_.pop_back();
          continue;
        }
        if (r.kind == Kind::KeptIf) {
          r.thenEnd = known_;
          known_ = r.before;
          Observed();
          Push(std::move(in));
          continue;
        }
        for (const Key& k : r.writes) EnsureKnown(k, in.loc);
        r.thenEnd = known_;
        for (const Key& k : r.writes) {  // memory back to the values before the If
          ValueId b = r.before[size_t(k.var)][size_t(k.elem)];
          if (known_[size_t(k.var)][size_t(k.elem)] != b) StoreTo(k, b, in.loc);
        }
        known_ = r.before;
        ValueId notc = b_.Binary(Op::Add, b_.Const({1, 0, 0, 0}, 1, in.loc), Op1(Op::Neg, r.cond, 1, in.loc), 1,
                                 in.loc);
        stack_.back().inElse = true;
        ValueId outer = kNone;  // the conjunction of the enclosing flattened blocks, without this If
        for (size_t q = stack_.size() - 1; q-- > 0 && outer == kNone;)
          if (stack_[q].kind == Kind::Flat) outer = stack_[q].inElse ? stack_[q].conjElse : stack_[q].conj;
        stack_.back().conjElse = outer == kNone ? notc : b_.Binary(Op::Mul, outer, notc, 1, in.loc);
        continue;
      }
      case Op::EndIf: {
        Region r = std::move(stack_.back());
        stack_.pop_back();
        if (r.kind == Kind::ConstThen) continue;
        if (r.kind == Kind::KeptIf) {
          Known endElse = known_;
          known_ = r.before;
          const Known& endThen = r.thenEnd.empty() ? endElse : r.thenEnd;
          for (size_t v = 0; v < known_.size(); ++v)
            for (size_t e = 0; e < known_[v].size(); ++e)
              if (endThen[v][e] != r.before[v][e] || endElse[v][e] != r.before[v][e]) known_[v][e] = kNone;
          Observed();
          Push(std::move(in));
          continue;
        }
        for (const Key& k : r.writes) EnsureKnown(k, in.loc);
        for (const Key& k : r.writes) {
          ValueId t = r.hasElse ? r.thenEnd[size_t(k.var)][size_t(k.elem)] : known_[size_t(k.var)][size_t(k.elem)];
          ValueId e = r.hasElse ? known_[size_t(k.var)][size_t(k.elem)] : r.before[size_t(k.var)][size_t(k.elem)];
          ValueId m = Merge(k, t, e, r, in.loc);
          if (m != known_[size_t(k.var)][size_t(k.elem)]) StoreTo(k, m, in.loc);
        }
        continue;
      }
      case Op::Loop: {
        Region r;
        r.kind = Kind::Loop;
        r.writes = WritesIn(i + 1, size_t(bm_.match[i]), nullptr);
        r.before = known_;
        for (const Key& k : r.writes) known_[size_t(k.var)][size_t(k.elem)] = kNone;
        stack_.push_back(std::move(r));
        Observed();
        Push(std::move(in));
        continue;
      }
      case Op::EndLoop: {
        Region r = std::move(stack_.back());
        stack_.pop_back();
        known_ = r.before;
        for (const Key& k : r.writes) known_[size_t(k.var)][size_t(k.elem)] = kNone;
        Observed();
        Push(std::move(in));
        continue;
      }
      case Op::Break:
      case Op::BreakIf:
        Observed();
        Push(std::move(in));
        continue;
      case Op::Load: {
        if (in.args.empty()) {
          ValueId& slot = known_[size_t(in.param)][size_t(in.param2)];
          if (slot != kNone) {
            map_[i] = slot;
            continue;
          }
          pending_[size_t(in.param)][size_t(in.param2)] = kNoStore;
          Push(std::move(in));
          slot = ValueId(g_.insts.size() - 1);
          map_[i] = slot;
          continue;
        }
        std::fill(pending_[size_t(in.param)].begin(), pending_[size_t(in.param)].end(), kNoStore);
        Push(std::move(in));
        map_[i] = ValueId(g_.insts.size() - 1);
        continue;
      }
      case Op::Store: {
        if (in.args.size() > 1) {
          for (ValueId& s : known_[size_t(in.param)]) s = kNone;
          Push(std::move(in));
        } else {
          StoreTo({in.param, in.param2}, in.args[0], in.loc);
        }
        continue;
      }
      case Op::Kill: {
        ValueId c = CurrentConj();
        if (c != kNone) {
          const ir::Inst& v = g_.insts[in.args[0]];
          if (v.op == Op::Const && v.width == 1 && v.f[0] < 0) {
            in.args[0] = Op1(Op::Neg, c, 1, in.loc);  // discard: kill where the branch runs
          } else {
            // clip(x): x * C is 0, not below 0, where the branch does not run
            in.args[0] = b_.Binary(Op::Mul, in.args[0], c, in.width, in.loc);
          }
        }
        Push(std::move(in));
        continue;
      }
      default: break;
    }
    if (ir::HasValue(in.op) && in.op != Op::Const) {
      map_[i] = Emit(std::move(in));  // folds where a forwarded Load made the arguments constant
    } else {
      Push(std::move(in));
      if (ir::HasValue(g_.insts.back().op)) map_[i] = ValueId(g_.insts.size() - 1);
    }
  }
}

}  // namespace

bool Flatten(ir::Function& f, const PassContext& ctx) {
  bool any = false;
  for (const ir::Inst& in : f.insts)
    if (!in.dead && in.op == Op::If && (!ctx.target.keepFlowControl || in.param == int(ir::FlowHint::Flatten)))
      any = true;
  if (!any) return false;
  Flattener fl(f, ctx);
  fl.Run();
  fl.DropUnread();
  f.insts = fl.Take();
  return true;
}

}  // namespace hlslc::opt

// Lowering, part 7: counted loops left to opt::Unroll (EntryRequest::unrollPass; docs/architecture.md "Flattened
// control flow"). A `for (int i = A; i < N; i += s)` with a constant trip (at most 1024, or n for [unroll(n)]) whose
// body does not write the counter is emitted as a structured Loop with LoopInfo::hint Unroll and the counter as
// LoopIndex (StructuredLoop), on every profile; opt::Unroll copies the body per iteration. Continue, return and
// breaks under run-time conditions are the flags and guards of a kept loop, the loop's break flag kept across the
// iterations; opt::Unroll guards the copies after a run-time exit.
//
// Sema's own unrolling takes decisions on the counter's constant value in each iteration; here the counter is a
// run-time value, so the decisions are taken on "counter-only" values (computed from LoopIndex and constants
// only: a constant in every unrolled copy) in a form that folds to the same code once unrolled:
//   - an if on a counter-only condition is a structured If (hint Flatten); opt::Unroll keeps the taken block;
//   - ?: on a counter-only condition, and the element selects of a counter-only index into a local array, matrix
//     or vector, are Lrps marked ir::kLrpSelect / ir::kLrpPick (exact picks once the weight is constant);
//   - a uniform array at a counter-only index is UniformIndexed, which opt::Unroll folds to the register.
// A break under a counter-only if is a Break in that If, which opt::Unroll keeps in the copy that takes it (the
// copies end there); a break under any other condition is flattened into the break flag, the loop's end a BreakIf
// on it. A continue or return under a counter-only if rejects the loop (lower.cpp: sema knows that flag in every
// iteration, where the copies' code would be composed differently).
// An if on a value computed from a variable the loop writes (a Load here) is a structured If too: opt::Unroll
// forwards what its copies store to their Loads while copying, so the condition folds where sema's unrolling would
// see a constant. Any other decision on a value that sema's unrolling might see as a constant (a ?: or an index
// computed from such a Load, or a counter-only value where no form above applies) rejects the loop: it is
// recorded (UnrollRejected) and LowerEntry lowers the entry again with that loop unrolled by sema. So is an index
// out of bounds in some iteration (sema's X3504 or its iteration snapshot), and an error anywhere.
#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

bool Lowerer::UnrollInPass(const ast::Stmt& s) {
  if (!req_.unrollPass || s.attr == "loop" || s.body.empty() || !s.body[0]) return false;
  if (std::find(oldUnroll_.begin(), oldUnroll_.end(), &s) != oldUnroll_.end()) return false;
  std::optional<CounterLoop> c = MatchCounter(s);
  if (!c) return false;
  int limit = s.attr == "unroll" && s.attrArg > 0 ? s.attrArg : 1024;  // past it sema reports X3511
  if (c->trip > limit) return false;
  WriteSet w;
  CollectWrites(*s.body[0], w);
  for (const std::string& n : w.names)
    if (n == c->var) return false;  // the body moves the counter
  // inside a loop sema unrolls, an iteration may be dropped (IterationSnapshot): that loop's business
  for (const Frame& f : frames_)
    for (const LoopCtx& l : f.loops)
      if (!l.structured) return false;
  int trip = c->trip;
  if (trip < 0 && !UniformTripCount(s)) {
    // a bound that folds (static const int N, N * 2): sema compares the counter with it in every iteration, so the
    // body must not write anything it names; evaluated once, here, on the values before the loop
    std::vector<const ast::Expr*> work{c->bound};
    while (!work.empty()) {
      const ast::Expr* e = work.back();
      work.pop_back();
      if (e->kind == ast::ExprKind::Ident || e->kind == ast::ExprKind::Call)
        for (const std::string& n : w.names)
          if (n == e->op) return false;
      if (e->kind == ast::ExprKind::Call || e->kind == ast::ExprKind::Assign || e->kind == ast::ExprKind::PreIncDec ||
          e->kind == ast::ExprKind::PostIncDec)
        return false;  // evaluated in every iteration by sema: its effects too
      for (const auto& a : e->args)
        if (a) work.push_back(a.get());
    }
    if (w.callsUser) return false;  // a callee may write a static the bound reads
    journals_.emplace_back();
    Val b = Expr(*c->bound);
    Journal j = std::move(journals_.back());
    journals_.pop_back();
    for (auto& [var, old] : j.saved) {
      var->comps = old.first;
      var->object = old.second;
    }
    std::optional<float> k = b.IsError() || !b.type.IsNumeric() ? std::nullopt : ConstScalar(b);
    if (!k) return false;
    trip = 0;
    for (long v = c->start; c->inclusive ? float(v) <= *k : float(v) < *k; v += c->step)
      if (++trip > limit) return false;
  }
  if (trip <= 0) return false;
  unrollTrip_ = trip;
  usedUnrollPass_ = true;
  return true;
}

int Lowerer::LoopDependence(ir::ValueId v) {
  if (unrollStack_.empty()) return 0;
  const size_t base = unrollStack_.front().start;
  int dep = 0;
  std::vector<ir::ValueId> work{v};
  std::unordered_set<ir::ValueId> seen;
  while (!work.empty()) {
    ir::ValueId id = work.back();
    work.pop_back();
    if (!seen.insert(id).second) continue;
    if (seen.size() > 20000) return dep | kDepLoad;  // too large to follow: treated as a decision that may differ
    const ir::Inst& in = func_.insts[id];
    if (in.op == ir::Op::Const) continue;
    if (id < base) {  // defined before the loop: the same run-time value in every iteration
      dep |= kDepOther;
      continue;
    }
    switch (in.op) {
      case ir::Op::LoopIndex:
        dep |= func_.loops[size_t(in.param)].hint == ir::FlowHint::Unroll ? kDepCounter : kDepOther;
        break;
      case ir::Op::Load: dep |= kDepLoad; break;
      case ir::Op::Input:
      case ir::Op::Uniform:
      case ir::Op::UniformIndexed:
      case ir::Op::Tex:
      case ir::Op::TexGrad:
      case ir::Op::Dsx:
      case ir::Op::Dsy: dep |= kDepOther; break;
      default:
        for (ir::ValueId a : in.args) work.push_back(a);
        break;
    }
  }
  return dep;
}

void Lowerer::UnrollDecision(ir::ValueId v, bool counterOk, bool loadOk) {
  int dep = LoopDependence(v);
  if (((dep & kDepLoad) && !loadOk) || (dep == kDepCounter && !counterOk)) RejectUnroll();
}

void Lowerer::RejectUnroll() {
  if (unrollStack_.empty()) return;
  const ast::Stmt* s = unrollStack_.front().stmt;
  if (std::find(unrollRejected_.begin(), unrollRejected_.end(), s) == unrollRejected_.end())
    unrollRejected_.push_back(s);
}

bool Lowerer::CounterInRange(Comp v, int lo, int hi) {
  // the values v takes in every combination of the unrolled loops' counters it depends on
  const size_t base = unrollStack_.empty() ? 0 : unrollStack_.front().start;
  std::vector<ir::ValueId> nodes;
  std::vector<ir::ValueId> work{v.id};
  std::unordered_set<ir::ValueId> seen;
  while (!work.empty()) {
    ir::ValueId id = work.back();
    work.pop_back();
    if (!seen.insert(id).second) continue;
    nodes.push_back(id);
    const ir::Inst& in = func_.insts[id];
    if (id >= base && in.op != ir::Op::LoopIndex && in.op != ir::Op::Const)
      for (ir::ValueId a : in.args) work.push_back(a);
  }
  std::sort(nodes.begin(), nodes.end());
  std::vector<int> loops;
  for (ir::ValueId id : nodes)
    if (func_.insts[id].op == ir::Op::LoopIndex) loops.push_back(func_.insts[id].param);
  std::sort(loops.begin(), loops.end());
  loops.erase(std::unique(loops.begin(), loops.end()), loops.end());
  long total = 1;
  for (int l : loops) total *= std::max(1, func_.loops[size_t(l)].trip);
  if (total > 65536) {
    RejectUnroll();
    return false;
  }
  std::unordered_map<ir::ValueId, size_t> pos;
  for (size_t k = 0; k < nodes.size(); ++k) pos[nodes[k]] = k;
  ir::Function g;
  g.insts.resize(nodes.size());
  std::vector<int> k(loops.size(), 0);
  for (long n = 0; n < total; ++n) {
    // outer loops first (their LoopInfos come first), the last counter fastest: iteration order
    long rest = n;
    for (size_t q = loops.size(); q-- > 0;) {
      int trip = std::max(1, func_.loops[size_t(loops[q])].trip);
      k[q] = int(rest % trip);
      rest /= trip;
    }
    for (size_t j = 0; j < nodes.size(); ++j) {
      ir::Inst in = func_.insts[nodes[j]];
      if (in.op == ir::Op::LoopIndex) {
        size_t q = size_t(std::find(loops.begin(), loops.end(), in.param) - loops.begin());
        const ir::LoopInfo& li = func_.loops[size_t(in.param)];
        in.op = ir::Op::Const;
        in.f = {float(li.start + k[q] * li.step), 0, 0, 0};
      } else if (in.op != ir::Op::Const) {
        for (ir::ValueId& a : in.args) a = ir::ValueId(pos[a]);
        auto r = ir::Evaluate(g, in);
        if (!r) {
          RejectUnroll();
          return false;
        }
        in.op = ir::Op::Const;
        in.f = *r;
        in.args.clear();
      }
      g.insts[j] = std::move(in);
    }
    float x = g.insts[pos[v.id]].f[v.c];
    if (!(x == float(int(x))) || int(x) < lo || int(x) >= hi) {  // sema: X3504, or an iteration dropped
      RejectUnroll();
      return false;
    }
  }
  return true;
}

void Lowerer::MarkSelects(size_t from, int kind) {
  for (size_t i = from; i < func_.insts.size(); ++i) {
    ir::Inst& in = func_.insts[i];
    if (in.op == ir::Op::Lrp && in.param == 0 && CounterOnly(in.args[0])) in.param = kind;
  }
}

}  // namespace hlslc::sema

// Lowering, part 6: flattened control flow (every if and loop the profile or the attributes do not keep): exit
// flags and guards, FlatIf's journal merge, loop unrolling with its iteration snapshots (docs/architecture.md
// "Flattened control flow"). Moved out of lower.cpp unchanged.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

using ast::ExprKind;
using ast::StmtKind;
Var* Lowerer::HiddenVar(const std::string& name, const Type& t, const SourceLoc& loc) {
  Var var;
  var.type = t;
  var.comps = Splat(ConstVal(0, loc), t).comps;
  Declared(var, name, int(scopes_.size()) - 1);
  auto& slot = scopes_.back()[name];
  slot = std::move(var);
  return &slot;
}

void Lowerer::SetFlag(Var* v, const SourceLoc& loc) {
  LValue lv;
  lv.var = v;
  lv.type = v->type;
  lv.indices = {0};
  Store(lv, ConstVal(1, loc), loc);
}

std::vector<Comp> Lowerer::ExitKey() {
  std::vector<Comp> key;
  if (frames_.empty()) return key;
  Frame& fr = frames_.back();
  if (fr.retFlag) key.push_back(fr.retFlag->comps[0]);
  if (!fr.loops.empty()) {
    key.push_back(fr.loops.back().brk->comps[0]);
    if (fr.loops.back().cont) key.push_back(fr.loops.back().cont->comps[0]);
  }
  return key;
}

Val Lowerer::ExitFlag(const SourceLoc& loc) {
  std::vector<Comp> key = ExitKey();
  Val r = ConstVal(0, loc, Base::Bool);
  bool first = true;
  for (const Comp& c : key) {
    const ir::Inst& in = func_.insts[c.id];
    if (in.op == ir::Op::Const) {
      if (in.f[c.c] == 0) continue;
      return ConstVal(1, loc, Base::Bool);
    }
    Val v;
    v.type = Type::Scalar(Base::Bool);
    v.comps = {c};
    r = first ? v : Map(ir::Op::Sat, Map2(ir::Op::Add, r, v, loc), loc);
    r.type = Type::Scalar(Base::Bool);
    first = false;
  }
  return r;
}

bool Lowerer::Dead() {
  for (const Comp& c : ExitKey()) {
    const ir::Inst& in = func_.insts[c.id];
    if (in.op == ir::Op::Const && in.f[c.c] != 0) return true;
  }
  return false;
}

void Lowerer::Guarded(const SourceLoc& loc, const std::function<void()>& fn, const WriteSet* writes, bool keepable) {
  if (Dead()) return;
  Frame& fr = frames_.back();
  std::vector<Comp> key = ExitKey();
  Val exited = ExitFlag(loc);
  if (ConstScalar(exited) || key == fr.guardKey) {  // no exit can have happened, or already guarded by it
    fn();
    return;
  }
  Val alive = Map2(ir::Op::Add, ConstVal(1, loc), Map(ir::Op::Neg, exited, loc), loc);
  alive.type = Type::Scalar(Base::Bool);
  std::vector<Comp> saved = fr.guardKey;
  auto body = [&] {
    frames_.back().guardKey = key;
    fn();
  };
  bool keep = StructuredGuards() && keepable;
  if ((keep || req_.flattenPass) && writes) {
    StructuredIf(alive, body, nullptr, *writes, loc, keep ? ir::FlowHint::Branch : ir::FlowHint::Flatten);
  } else {
    const Var* only = nullptr;
    int runtime = 0;
    auto flag = [&](const Var* v) {
      if (v && func_.insts[v->comps[0].id].op != ir::Op::Const) ++runtime, only = v;
    };
    flag(fr.retFlag);
    if (!fr.loops.empty()) flag(fr.loops.back().brk), flag(fr.loops.back().cont);
    guardFlag_ = runtime == 1 && exited.comps.size() == 1 && exited.comps[0] == only->comps[0] ? only : nullptr;
    if (guardFlag_) {
      ir::ValueId a = Materialize(alive, loc);
      alive = FromValue(a, Type::Scalar(Base::Bool));
      aliveOf_[a] = guardFlag_;
    }
    FlatIf(alive, body, nullptr, loc);
  }
  frames_.back().guardKey = saved;
}

void Lowerer::StatementList(const std::vector<ast::StmtPtr>& body, size_t from) {
  for (size_t i = from; i < body.size(); ++i) {
    if (diags_.TooMany() || Dead()) return;
    std::vector<Comp> before = ExitKey();
    Statement(*body[i]);
    if (i + 1 == body.size() || Dead()) return;
    if (ExitKey() != before) {  // an exit may have happened: the rest runs only where it did not
      WriteSet rest;
      if (StructuredGuards() || req_.flattenPass)
        for (size_t k = i + 1; k < body.size(); ++k) CollectWrites(*body[k], rest);
      Guarded(body[i + 1]->loc, [&] { StatementList(body, i + 1); }, &rest);
      return;
    }
  }
}

void Lowerer::FlatIf(const Val& cond, const std::function<void()>& thenFn, const std::function<void()>* elseFn,
                     const SourceLoc& loc) {
  const Var* monotone = guardFlag_;  // see guardFlag_
  guardFlag_ = nullptr;
  size_t start = func_.insts.size();
  ir::ValueId cv = Materialize(cond, loc);
  if (!conditions_.empty()) cv = b_.Binary(ir::Op::Mul, conditions_.back(), cv, 1, loc);
  // Both branches run on the variables in place; the journal keeps the value each written variable had
  // before the branch, so only what a branch writes is saved, restored and merged (copying every scope per
  // if/else would be quadratic). Each branch body is its own scope.
  journals_.emplace_back();
  conditions_.push_back(cv);
  scopes_.emplace_back();
  thenFn();
  scopes_.pop_back();
  conditions_.pop_back();
  std::vector<std::vector<Comp>> thenComps;
  size_t thenWritten = journals_.back().saved.size();
  for (auto& [var, old] : journals_.back().saved) {
    thenComps.push_back(var->comps);
    var->comps = old.first;
    var->object = old.second;
  }
  if (elseFn) {
    ir::ValueId notc = b_.Binary(ir::Op::Add, b_.Const({1, 0, 0, 0}, 1, loc),
                                 b_.Unary(ir::Op::Neg, Materialize(cond, loc), 1, loc), 1, loc);
    if (!conditions_.empty()) notc = b_.Binary(ir::Op::Mul, conditions_.back(), notc, 1, loc);
    conditions_.push_back(notc);
    scopes_.emplace_back();
    (*elseFn)();
    scopes_.pop_back();
    conditions_.pop_back();
  }
  Journal journal = std::move(journals_.back());
  journals_.pop_back();
  // Merge: every variable whose components differ becomes lerp(cond, then, else), in scope order (statics
  // last), by name within a scope; a float4 whose four components differ merges in one vector lrp (up to 4
  // at a time), so a float4 stays 4-wide.
  ir::ValueId condScalar = Materialize(cond, loc);
  std::vector<size_t> order(journal.saved.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const Var& x = *journal.saved[a].first;
    const Var& y = *journal.saved[b].first;
    return std::tie(x.level, x.name) < std::tie(y.level, y.name);
  });
  for (size_t k : order) {
    Var& elseVar = *journal.saved[k].first;
    const std::vector<Comp>& thenVar = k < thenWritten ? thenComps[k] : journal.saved[k].second.first;
    if (thenVar == elseVar.comps) continue;
    bool flag = elseVar.name.rfind("$brk", 0) == 0 || elseVar.name.rfind("$cont", 0) == 0 || elseVar.name.rfind("$retf", 0) == 0;
    if (&elseVar == monotone && !elseFn) {
      elseVar.comps = thenVar;
      continue;
    }
    if (flag && thenVar.size() == 1 && func_.insts[thenVar[0].id].op == ir::Op::Const && func_.insts[thenVar[0].id].f[thenVar[0].c] == 1) {
      // a flag set in the branch: lrp(c, 1, f) = max(c, f) for 0/1 values (one slot, lrp is two)
      elseVar.comps = {{b_.Binary(ir::Op::Max, condScalar, MaterializeComps(elseVar.comps, loc), 1, loc), 0}};
      continue;
    }
    if (monotone && !elseFn) {
      // then = mad/lrp(alive', d, else) with alive' a later "1 - flag" of this branch's flag: already merged
      bool merged = true;
      for (size_t q = 0; q < elseVar.comps.size() && merged; ++q) {
        if (thenVar[q] == elseVar.comps[q]) continue;
        Comp t = Underlying(thenVar[q]);
        const ir::Inst& ti = func_.insts[t.id];
        merged = (ti.op == ir::Op::Mad || ti.op == ir::Op::Lrp) && ti.args[0] >= start;
        if (!merged) break;
        auto it = aliveOf_.find(ti.args[0]);
        ir::ValueId ev = ti.args[2];
        merged = it != aliveOf_.end() && it->second == monotone &&
                 Underlying({ev, uint8_t(func_.insts[ev].width == 1 ? 0 : t.c)}) == Underlying(elseVar.comps[q]);
      }
      if (merged) {
        elseVar.comps = thenVar;
        continue;
      }
    }
    bool half = elseVar.type.base == Base::Half ||
                (elseVar.type.cls == Class::Array && elseVar.type.elem && elseVar.type.elem->base == Base::Half);
    std::vector<size_t> diff;
    // equal: the same component, or two literals with the same bits (lrp(c, 0, 0) is 0)
    auto same = [&](Comp a, Comp b) {
      if (a == b) return true;
      const ir::Inst& x = func_.insts[a.id];
      const ir::Inst& y = func_.insts[b.id];
      return x.op == ir::Op::Const && y.op == ir::Op::Const && std::memcmp(&x.f[a.c], &y.f[b.c], sizeof(float)) == 0;
    };
    size_t differ = 0;  // components that are not the same value (a literal of the same bits is the same)
    for (size_t q = 0; q < elseVar.comps.size(); ++q) {
      if (!(thenVar[q] == elseVar.comps[q])) diff.push_back(q);
      if (!same(thenVar[q], elseVar.comps[q])) ++differ;
    }
    if (differ == 0) continue;
    // one vector lrp when all four components of a 4-wide variable differ (a float4 stays 4-wide); otherwise one
    // per scalar: a narrower vector lrp could end up at an offset inside a later compose, which needs a swizzle
    // ps_2_0 lacks (codegen does not legalise that yet)
    size_t group = elseVar.comps.size() == 4 && diff.size() == 4 ? 4 : 1;
    if (group == 1)
      diff.erase(std::remove_if(diff.begin(), diff.end(), [&](size_t q) { return same(thenVar[q], elseVar.comps[q]); }),
                 diff.end());
    for (size_t g = 0; g < diff.size(); g += group) {
      size_t n = std::min<size_t>(group, diff.size() - g);
      std::vector<Comp> tc, ec;
      for (size_t j = 0; j < n; ++j) {
        tc.push_back(thenVar[diff[g + j]]);
        ec.push_back(elseVar.comps[diff[g + j]]);
      }
      // an accumulation (then = else + d, as in r.x += 1): mad(c, d, else), which is the then value exactly where c
      // is 1 (lrp computes (t - e) + e) and one slot instead of lrp's two
      std::vector<Comp> dc;
      for (size_t j = 0; j < n; ++j) {
        Comp t = Underlying(tc[j]);
        const ir::Inst& ti = func_.insts[t.id];
        if (ti.op != ir::Op::Add) break;
        Comp e = Underlying(ec[j]);
        auto argComp = [&](int a) {
          ir::ValueId av = ti.args[size_t(a)];
          return Underlying({av, uint8_t(func_.insts[av].width == 1 ? 0 : t.c)});
        };
        if (argComp(0) == e) dc.push_back({ti.args[1], uint8_t(func_.insts[ti.args[1]].width == 1 ? 0 : t.c)});
        else if (argComp(1) == e) dc.push_back({ti.args[0], uint8_t(func_.insts[ti.args[0]].width == 1 ? 0 : t.c)});
        else break;
      }
      ir::ValueId e = MaterializeComps(ec, loc);
      ir::ValueId m;
      if (dc.size() == n) {
        m = b_.Ternary(ir::Op::Mad, condScalar, MaterializeComps(dc, loc), e, int(n), loc);
      } else {
        ir::ValueId t = MaterializeComps(tc, loc);
        m = b_.Ternary(ir::Op::Lrp, condScalar, t, e, int(n), loc);
      }
      if (half && func_.insts[m].op != ir::Op::Const) func_.insts[m].partial = true;
      for (size_t j = 0; j < n; ++j) elseVar.comps[diff[g + j]] = {m, uint8_t(n == 1 ? 0 : j)};
    }
  }
}

void Lowerer::Loop(const ast::Stmt& s) {
  scopes_.emplace_back();
  size_t loopScope = scopes_.size() - 1;
  if (s.init) Statement(*s.init);
  Frame& fr = frames_.back();
  LoopCtx ctx;
  ctx.brk = HiddenVar("$brk", Type::Scalar(Base::Bool), s.loc);
  fr.loops.push_back(ctx);
  // fxc unrolls a loop at most 1024 times ([unroll(n)] asks for n); past that it cannot.
  bool explicitCount = s.attr == "unroll" && s.attrArg > 0;
  int limit = explicitCount ? s.attrArg : 1024;
  int n = 0;
  bool first = true;
  bool failed = false;
  // this iteration runs only where no run-time break or return happened (see LoopCtx::outOfBounds)
  auto mayNotRun = [&] {
    Frame& f = frames_.back();
    auto runtime = [&](const Var* v) { return v && func_.insts[v->comps[0].id].op != ir::Op::Const; };
    return runtime(f.loops.back().brk) || runtime(f.retFlag);
  };
  IterationSnapshot snap;
  auto dropped = [&] {  // the iteration named an element out of bounds: it is not part of the loop
    if (!frames_.back().loops.back().outOfBounds) return false;
    RestoreSnapshot(snap);
    return true;
  };
  for (;; ++n) {
    if (Dead() || diags_.HasErrors()) break;
    frames_.back().loops.back().uncertain = mayNotRun();
    snap = TakeSnapshot();
    bool runtimeCond = false;
    if (!(s.kind == StmtKind::Do && first) && s.expr) {
      // The condition is evaluated where the loop is still running; once it is false there, the loop is done.
      Val c;
      WriteSet cw;
      if (req_.flattenPass) CollectWrites(*s.expr, cw);
      if (req_.flattenPass && cw.names.empty() && !cw.callsUser) {
        c = Expr(*s.expr);  // a condition without side effects: its value matters only where the loop runs
      } else {
        Guarded(s.expr->loc, [&] { c = Expr(*s.expr); });
      }
      if (dropped()) break;
      if (Dead()) break;
      if (c.IsError() || c.comps.empty()) break;
      if (c.comps.size() != 1) {
        diags_.Warning(s.expr->loc, 3206, "implicit truncation of vector type");
        c.comps.resize(1);
        c.type = Type::Scalar(c.type.base);
      }
      auto k = ConstScalar(c);
      if (k && *k == 0) break;
      if (!k) {  // a run-time condition: if (!cond) break;
        runtimeCond = true;
        ir::Op cop = func_.insts[Underlying(c.comps[0]).id].op;
        Val stop = cop == ir::Op::Slt || cop == ir::Op::Sge  // a comparison is 0 or 1: 1 - c
                       ? Map2(ir::Op::Add, ConstVal(1, s.expr->loc), Map(ir::Op::Neg, c, s.expr->loc), s.expr->loc)
                       : Map2(ir::Op::Sge, ConstVal(0, s.expr->loc), Map(ir::Op::Abs, c, s.expr->loc), s.expr->loc);
        auto setBrk = [&] { SetFlag(frames_.back().loops.back().brk, s.expr->loc); };
        if (req_.flattenPass) {
          WriteSet bw;
          bw.names = {"$brk"};
          Guarded(
              s.expr->loc,
              [&] { StructuredIf(stop, setBrk, nullptr, bw, s.expr->loc, ir::FlowHint::Flatten); }, &bw, false);
        } else {
          Guarded(s.expr->loc, [&] { FlatIf(stop, setBrk, nullptr, s.expr->loc); });
        }
        if (Dead()) break;
      }
    }
    first = false;
    // [unroll(n)] on a loop whose condition depends on the input: n iterations, each behind its guarded break
    if (n == limit && explicitCount && runtimeCond) break;
    if (n == limit) {
      UnrollFailed(s);  // kept as a loop in the next run where the profile can (LowerEntry)
      diags_.Error(s.loc, 3511, fmt::format("unable to unroll loop, loop does not appear to terminate in a timely manner "
                                            "({} iterations)",
                                            limit));
      failed = true;
      break;
    }
    scopes_.emplace_back();
    frames_.back().loops.back().cont = HiddenVar("$cont", Type::Scalar(Base::Bool), s.loc);
    frames_.back().loops.back().uncertain = frames_.back().loops.back().uncertain || mayNotRun();
    WriteSet bodyWrites;
    if (req_.flattenPass) CollectWrites(*s.body[0], bodyWrites);
    Guarded(s.loc, [&] { Statement(*s.body[0]); }, req_.flattenPass ? &bodyWrites : nullptr, false);
    frames_.back().loops.back().cont = nullptr;
    scopes_.pop_back();
    if (dropped()) break;
    if (diags_.HasErrors()) break;
    if (s.step) {
      // The step of a loop whose counter lives in the loop's own scope runs unguarded: after a break its value is
      // never read, and keeping it constant keeps the trip count known. Other steps run where the loop continues.
      journals_.emplace_back();
      Expr(*s.step);
      Journal probe = std::move(journals_.back());
      journals_.pop_back();
      bool local = true;
      for (auto& [var, old] : probe.saved) {
        bool inLoopScope = false;
        for (auto& [name, v] : scopes_[loopScope]) inLoopScope = inLoopScope || &v == var;
        local = local && inLoopScope;
      }
      if (!local) {
        for (auto& [var, old] : probe.saved) {
          var->comps = old.first;
          var->object = old.second;
        }
        WriteSet stepWrites;
        if (req_.flattenPass) CollectWrites(*s.step, stepWrites);
        Guarded(s.step->loc, [&] { Expr(*s.step); }, req_.flattenPass ? &stepWrites : nullptr, false);
      } else {
        // the journals open around the loop must still see these writes
        for (auto& [var, old] : probe.saved)
          for (size_t j = size_t(std::max(var->born, 0)); j < journals_.size(); ++j) {
            Journal& jr = journals_[j];
            if (jr.seen.emplace(var, jr.saved.size()).second) jr.saved.push_back({var, old});
          }
      }
      if (dropped()) break;
    }
  }
  (void)failed;
  frames_.back().loops.pop_back();
  scopes_.pop_back();
}

Comp Lowerer::Underlying(Comp c) {
  for (;;) {
    const ir::Inst& in = func_.insts[c.id];
    if (in.op == ir::Op::Swizzle) {
      c = {in.args[0], in.swz[c.c]};
    } else if (in.op == ir::Op::Compose) {
      int k = c.c;
      size_t a = 0;
      while (a < in.args.size() && k >= func_.insts[in.args[a]].width) k -= func_.insts[in.args[a]].width, ++a;
      if (a == in.args.size()) return c;
      c = {in.args[a], uint8_t(k)};
    } else {
      return c;
    }
  }
}

Lowerer::IterationSnapshot Lowerer::TakeSnapshot() {
  IterationSnapshot snap;
  for (auto& scope : scopes_)
    for (auto& [name, v] : scope) snap.vars.push_back({&v, {v.comps, v.object}});
  for (auto& [name, v] : statics_) snap.vars.push_back({&v, {v.comps, v.object}});
  for (const Journal& j : journals_) snap.journalSizes.push_back(j.saved.size());
  snap.guardKey = frames_.back().guardKey;
  snap.insts = func_.insts.size();
  snap.irVars = func_.vars.size();
  snap.loops = func_.loops.size();
  return snap;
}

// Back to the state of the snapshot, which was taken in the same scope, with the same journals open: the variables'
// values, the journals' first writes and the IR (the iteration's instructions, balanced markers included, go).
void Lowerer::RestoreSnapshot(const IterationSnapshot& snap) {
  for (const auto& [v, old] : snap.vars) {
    v->comps = old.first;
    v->object = old.second;
  }
  for (size_t j = 0; j < snap.journalSizes.size() && j < journals_.size(); ++j) {
    Journal& jr = journals_[j];
    while (jr.saved.size() > snap.journalSizes[j]) {
      jr.seen.erase(jr.saved.back().first);
      jr.saved.pop_back();
    }
  }
  frames_.back().guardKey = snap.guardKey;
  func_.insts.resize(snap.insts);
  func_.vars.resize(snap.irVars);
  func_.loops.resize(snap.loops);
  for (auto it = uniformRegs_.begin(); it != uniformRegs_.end();)
    it = it->second >= snap.insts ? uniformRegs_.erase(it) : std::next(it);
  for (auto it = irVarOf_.begin(); it != irVarOf_.end();)
    it = size_t(it->second) >= snap.irVars ? irVarOf_.erase(it) : std::next(it);
  frames_.back().loops.back().outOfBounds = false;
}

bool Lowerer::IndexEndsLoop() {
  for (auto f = frames_.rbegin(); f != frames_.rend(); ++f)
    for (auto l = f->loops.rbegin(); l != f->loops.rend(); ++l)
      if (!l->structured && l->uncertain) {
        l->outOfBounds = true;
        return true;
      }
  return false;
}

}  // namespace hlslc::sema

// Lowering, part 6: flattened control flow (every if and loop the profile or the attributes do not keep): exit
// flags and the guards after an exit (If [Flatten] markers: opt::Flatten merges them), loop unrolling with its
// iteration snapshots (docs/architecture.md "Flattened control flow").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

namespace {
constexpr size_t kMaxUnrolledInsts = size_t(1) << 18;  // as opt::Unroll's kMaxInsts
}  // namespace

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

void Lowerer::Guarded(const SourceLoc& loc, const std::function<void()>& fn, const WriteSet& writes, bool keepable) {
  if (Dead()) return;
  Frame& fr = frames_.back();
  std::vector<Comp> key = ExitKey();
  Val exited = ExitFlag(loc);
  // no exit can have happened, or already guarded by it. Not an unrolling decision (UnrollDecision): in a loop left to
  // opt::Unroll the flags are Loads, which the pass's guards of the copies test as sema's unrolling tests the values
  const bool noExit = exited.comps.size() == 1 && func_.insts[exited.comps[0].id].op == ir::Op::Const;
  if (noExit || key == fr.guardKey) {
    fn();
    return;
  }
  // Each guard nests the rest of its block one level deeper (here and in the recursion that lowers it): past
  // 1024 levels, as the parser's limit on nested blocks, X3095 instead of a stack overflow (a loop body of
  // thousands of `if (c) break;`).
  if (guardDepth_ >= 1024) {
    if (!guardTooDeep_)
      diags_.Error(loc, 3095, "statements nested too deeply: more than 1024 break, continue or return statements "
                              "guard the rest of one block");
    guardTooDeep_ = true;
    return;
  }
  struct DepthGuard {
    int& d;
    explicit DepthGuard(int& x) : d(x) { ++d; }
    ~DepthGuard() { --d; }
  } depth(guardDepth_);
  Val alive = Map2(ir::Op::Add, ConstVal(1, loc), Map(ir::Op::Neg, exited, loc), loc);
  alive.type = Type::Scalar(Base::Bool);
  std::vector<Comp> saved = fr.guardKey;
  auto body = [&] {
    frames_.back().guardKey = key;
    fn();
  };
  // an If [Flatten] (opt::Flatten merges the flags and values), kept only under /Gfp with dynamic flow control
  bool keep = StructuredGuards() && keepable;
  StructuredIf(alive, body, nullptr, writes, loc, keep ? ir::FlowHint::Branch : ir::FlowHint::Flatten);
  frames_.back().guardKey = saved;
}

void Lowerer::StatementList(const std::vector<ast::StmtPtr>& body, size_t from) {
  for (size_t i = from; i < body.size(); ++i) {
    if (diags_.TooMany() || Dead()) return;
    std::vector<Comp> before = ExitKey();
    Statement(*body[i]);
    if (i + 1 == body.size() || Dead()) return;
    if (ExitKey() != before) {  // an exit may have happened: the rest runs only where it did not
      auto cached = listWrites_.find(&body);
      if (cached == listWrites_.end()) {
        WriteSet all;
        for (const auto& b : body) CollectWrites(*b, all);
        std::sort(all.names.begin(), all.names.end());
        all.names.erase(std::unique(all.names.begin(), all.names.end()), all.names.end());
        cached = listWrites_.emplace(&body, std::move(all)).first;
      }
      const WriteSet rest = cached->second;  // a copy: the guarded statements may add lists to the cache
      Guarded(body[i + 1]->loc, [&] { StatementList(body, i + 1); }, rest);
      return;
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
      CollectWrites(*s.expr, cw);
      if (cw.names.empty() && !cw.callsUser) {
        c = Expr(*s.expr);  // a condition without side effects: its value matters only where the loop runs
      } else {
        // its side effects happen only where the loop still runs (under the guard); its value crosses the guard
        // in a hidden variable
        Var* cv = HiddenVar("$cond", Type::Scalar(Base::Float), s.expr->loc);
        cw.names.push_back("$cond");
        Val inner;
        Guarded(
            s.expr->loc,
            [&] {
              inner = Expr(*s.expr);
              if (inner.IsError() || inner.comps.empty()) return;
              LValue lv;
              lv.var = cv;
              lv.type = cv->type;
              lv.indices = {0};
              Val head;
              head.type = Type::Scalar(Base::Float);
              head.comps = {inner.comps[0]};
              Store(lv, head, s.expr->loc);
            },
            cw, false);
        c = inner;
        if (!c.IsError() && !c.comps.empty()) c.comps.assign(c.comps.size(), cv->comps[0]);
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
        WriteSet bw;
        bw.names = {"$brk"};
        Guarded(
            s.expr->loc, [&] { StructuredIf(stop, setBrk, nullptr, bw, s.expr->loc, ir::FlowHint::Flatten); }, bw,
            false);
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
    // nested loops multiply: past kMaxUnrolledInsts instructions the unrolled code cannot fit any profile
    // (opt::Unroll's limit; 1024 x 1024 nested iterations took 19 s and 1.8 GB before)
    if (func_.insts.size() > kMaxUnrolledInsts) {
      UnrollFailed(s);
      diags_.Error(s.loc, 3511, fmt::format("unable to unroll loop, unrolled loop is too large (more than {} "
                                            "instructions)",
                                            kMaxUnrolledInsts));
      break;
    }
    scopes_.emplace_back();
    frames_.back().loops.back().cont = HiddenVar("$cont", Type::Scalar(Base::Bool), s.loc);
    frames_.back().loops.back().uncertain = frames_.back().loops.back().uncertain || mayNotRun();
    WriteSet bodyWrites;
    CollectWrites(*s.body[0], bodyWrites);
    Guarded(s.loc, [&] { Statement(*s.body[0]); }, bodyWrites, false);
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
        CollectWrites(*s.step, stepWrites);
        Guarded(s.step->loc, [&] { Expr(*s.step); }, stepWrites, false);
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

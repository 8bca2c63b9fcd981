// Lowering, part 4: structured control flow for targets that keep it (EntryRequest::keepFlowControl, ir.h
// "Structure"). A variable a branch or loop body may write is mirrored in an IR variable around the construct:
// Store before it, Store at the end of each branch / iteration (and before each Break), Load after it (and at
// the top of a loop body). Which variables: the names the construct's statements assign (CollectWrites, a
// syntactic over-approximation); a write the scan missed is reported, never miscompiled.
#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <set>
#include <string_view>

#include "compiler/sema/intrinsics_table.h"
#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

using ast::ExprKind;
using ast::StmtKind;

namespace {

const ast::Expr* RootOf(const ast::Expr* e) {
  while (e && (e->kind == ExprKind::Member || e->kind == ExprKind::Index || e->kind == ExprKind::Cast) && !e->args.empty()) e = e->args[0].get();
  return e;
}

}  // namespace

void Lowerer::CollectWrites(const ast::Expr& e, WriteSet& w) {
  switch (e.kind) {
    case ExprKind::Assign:
    case ExprKind::PreIncDec:
    case ExprKind::PostIncDec:
      if (const ast::Expr* r = RootOf(e.args.empty() ? nullptr : e.args[0].get()); r && r->kind == ExprKind::Ident)
        w.names.push_back(r->op);
      break;
    case ExprKind::Call:
      if (funcsByName_.count(e.op)) {
        w.callsUser = true;  // a callee may write statics and its out arguments
        for (const auto& a : e.args)
          if (const ast::Expr* r = RootOf(a.get()); r && r->kind == ExprKind::Ident) w.names.push_back(r->op);
      } else if (const IntrinsicDef* d = FindIntrinsic(e.op); d && d->args == IntrinsicArgs::NumericOut) {
        for (size_t i = d->inArgs; i < e.args.size(); ++i)  // sincos, frexp, modf write their out arguments
          if (const ast::Expr* r = RootOf(e.args[i].get()); r && r->kind == ExprKind::Ident) w.names.push_back(r->op);
      }
      break;
    default: break;
  }
  for (const auto& a : e.args)
    if (a) CollectWrites(*a, w);
}

void Lowerer::CollectWrites(const ast::Stmt& s, WriteSet& w) {
  switch (s.kind) {
    case StmtKind::Return:
      w.names.push_back("$retf");
      w.names.push_back("$ret");
      break;
    case StmtKind::Break: w.names.push_back("$brk"); break;
    case StmtKind::Continue: w.names.push_back("$cont"); break;
    default: break;
  }
  for (const ast::VarDecl& d : s.decls)
    if (d.init) CollectWrites(*d.init, w);
  if (s.expr) CollectWrites(*s.expr, w);
  if (s.step) CollectWrites(*s.step, w);
  if (s.init) CollectWrites(*s.init, w);
  for (const auto& b : s.body)
    if (b) CollectWrites(*b, w);
}

std::vector<Lowerer::Mirror> Lowerer::Track(const WriteSet& w) {
  std::vector<Mirror> out;
  auto add = [&](Var* v) {
    if (!v || v->type.Components() <= 0 || v->object >= 0 || v->type.cls == Class::Object) return;
    for (const Mirror& m : out)
      if (m.var == v) return;
    Mirror m;
    m.var = v;
    // irVarOf_ is keyed by address: a variable of a scope that has ended may have left its entry to a new
    // variable at the same address. The entry is reused only for the same shape (the old one is dead).
    const int n = v->type.Components();
    auto it = irVarOf_.find(v);
    if (it != irVarOf_.end() && func_.vars[size_t(it->second)].width == uint8_t(std::min(n, 4)) &&
        func_.vars[size_t(it->second)].elements == (n + 3) / 4 &&
        func_.vars[size_t(it->second)].partial ==
            (v->type.base == Base::Half ||
             (v->type.cls == Class::Array && v->type.elem && v->type.elem->base == Base::Half))) {
      m.irVar = it->second;
    } else {
      ir::VarInfo info;
      info.name = v->name.empty() ? "$t" : v->name;
      info.width = uint8_t(std::min(n, 4));
      info.elements = (n + 3) / 4;
      info.partial = v->type.base == Base::Half ||
                     (v->type.cls == Class::Array && v->type.elem && v->type.elem->base == Base::Half);
      func_.vars.push_back(info);
      m.irVar = int(func_.vars.size() - 1);
      irVarOf_[v] = m.irVar;
    }
    out.push_back(m);
  };
  // w.names repeats a name once per write (every break of a body adds "$brk"): look each name up once, as a
  // guard nest of n breaks tracks the n names of the rest at a scope depth of n (n^3 lookups before)
  std::set<std::string_view> seen;
  for (const std::string& n : w.names)
    if (seen.insert(n).second) add(Lookup(n));
  if (w.callsUser)
    for (auto& [name, v] : statics_)
      if (!v.isConst) add(&v);
  return out;
}

void Lowerer::StoreMirrors(const std::vector<Mirror>& ms, const SourceLoc& loc) {
  for (const Mirror& m : ms) {
    const ir::VarInfo& info = func_.vars[size_t(m.irVar)];
    const std::vector<Comp>& comps = m.var->comps;
    for (int e = 0; e < info.elements; ++e) {
      std::vector<Comp> chunk;
      for (int k = 0; k < info.width; ++k) {
        size_t q = std::min(comps.size() - 1, size_t(e * 4 + k));
        chunk.push_back(comps[q]);
      }
      ir::Inst st;
      st.op = ir::Op::Store;
      st.width = info.width;
      st.args = {MaterializeComps(chunk, loc)};
      st.param = m.irVar;
      st.param2 = e;
      st.loc = loc;
      func_.insts.push_back(st);
    }
  }
}

void Lowerer::LoadMirrors(const std::vector<Mirror>& ms, const SourceLoc& loc) {
  for (const Mirror& m : ms) {
    const ir::VarInfo& info = func_.vars[size_t(m.irVar)];
    std::vector<Comp>& comps = m.var->comps;
    for (int e = 0; e < info.elements; ++e) {
      ir::Inst ld;
      ld.op = ir::Op::Load;
      ld.width = info.width;
      ld.param = m.irVar;
      ld.param2 = e;
      ld.partial = info.partial;
      ld.loc = loc;
      func_.insts.push_back(ld);
      ir::ValueId id = ir::ValueId(func_.insts.size() - 1);
      for (int k = 0; k < info.width && size_t(e * 4 + k) < comps.size(); ++k)
        comps[size_t(e * 4 + k)] = {id, uint8_t(info.width == 1 ? 0 : k)};
    }
  }
}

void Lowerer::Marker(ir::Op op, std::vector<ir::ValueId> args, int param, const SourceLoc& loc) {
  ir::Inst in;
  in.op = op;
  in.width = 1;
  in.args = std::move(args);
  in.param = param;
  in.loc = loc;
  func_.insts.push_back(std::move(in));
}

void Lowerer::CloseBlock(size_t openedAt) {
  // Values defined inside the block are out of scope after it: forget cached uniform registers made there.
  for (auto it = uniformRegs_.begin(); it != uniformRegs_.end();)
    it = it->second >= openedAt ? uniformRegs_.erase(it) : std::next(it);
}

bool Lowerer::CheckMirrored(const Journal& j, const std::vector<Mirror>& ms, const SourceLoc& loc) {
  for (const auto& [var, old] : j.saved) {
    bool ok = false;
    for (const Mirror& m : ms) ok = ok || m.var == var;
    if (!ok && var->type.Components() > 0 && var->object < 0) {
      NotSupported(loc, fmt::format("a write to '{}' inside flow control that hlslc cannot follow", var->name));
      return false;
    }
  }
  return true;
}

void Lowerer::StructuredIf(const Val& cond, const std::function<void()>& thenFn, const std::function<void()>* elseFn,
                           const WriteSet& writes, const SourceLoc& loc, ir::FlowHint hint) {
  std::vector<Mirror> ms = Track(writes);
  const int flat = hint == ir::FlowHint::Flatten ? 1 : 0;
  const bool counterIf = counterIf_;  // a break in it is a Break (unroll_loop.cpp), not the flattened flag
  counterIf_ = false;
  StoreMirrors(ms, loc);
  std::vector<std::vector<Comp>> before;
  for (const Mirror& m : ms) before.push_back(m.var->comps);
  ir::ValueId c = Materialize(cond, loc);
  journals_.emplace_back();
  size_t opened = func_.insts.size();
  const size_t ifAt = opened;
  Marker(ir::Op::If, {c}, int(hint), loc);
  ++structDepth_;
  if (!counterIf) flatDepth_ += flat;
  scopes_.emplace_back();
  thenFn();
  // a branch that certainly exits (return, break, continue) leaves its sampler assignments behind it
  if (Dead()) journals_.back().objectChanged.clear();
  scopes_.pop_back();
  StoreMirrors(ms, loc);
  std::vector<std::vector<Comp>> thenEnd, elseEnd = before;
  for (const Mirror& m : ms) thenEnd.push_back(m.var->comps);
  for (size_t k = 0; k < ms.size(); ++k) ms[k].var->comps = before[k];
  CloseBlock(opened);
  if (elseFn) {
    opened = func_.insts.size();
    Marker(ir::Op::Else, {}, 0, loc);
    auto changedInThen = journals_.back().objectChanged;
    scopes_.emplace_back();
    (*elseFn)();
    if (Dead()) journals_.back().objectChanged = std::move(changedInThen);
    scopes_.pop_back();
    StoreMirrors(ms, loc);
    for (size_t k = 0; k < ms.size(); ++k) elseEnd[k] = ms[k].var->comps;
    for (size_t k = 0; k < ms.size(); ++k) ms[k].var->comps = before[k];
    CloseBlock(opened);
  }
  Marker(ir::Op::EndIf, {}, 0, loc);
  --structDepth_;
  if (!counterIf) flatDepth_ -= flat;
  Journal j = std::move(journals_.back());
  journals_.pop_back();
  // restore what the branches wrote (the journal's values are the ones before the if), then reload the mirrors;
  // a sampler variable a branch assigned another sampler is ambiguous after the if
  for (auto& [var, old] : j.saved) {
    var->comps = old.first;
    var->object = j.objectChanged.count(var) ? kAmbiguousObject : old.second;
  }
  // an if on a counter-only condition in a loop opt::Unroll unrolls: a break in it is the Break marker, and the
  // flag only makes the rest of the branch dead (it is 0 again here), so it is not mirrored
  if (counterIf && !frames_.back().loops.empty())
    std::erase_if(j.saved, [&](const auto& p) { return p.first == frames_.back().loops.back().brk; });
  CheckMirrored(j, ms, loc);
  LoadMirrors(ms, loc);
  if (flat) {
    // a component neither branch changed keeps its value (a constant stays one for indexing and unrolling, as the
    // journal merge kept it; the write set is a syntactic over-approximation)
    for (size_t k = 0; k < ms.size(); ++k) {
      std::vector<Comp>& comps = ms[k].var->comps;
      for (size_t q = 0; q < comps.size() && q < thenEnd[k].size() && q < elseEnd[k].size(); ++q)
        if (thenEnd[k][q] == elseEnd[k][q] && thenEnd[k][q].id < ifAt) comps[q] = thenEnd[k][q];
    }
  }
  // the outer journals must see that these variables changed
  for (const Mirror& m : ms)
    for (size_t q = size_t(std::max(m.var->born, 0)); q < journals_.size(); ++q) {
      Journal& jr = journals_[q];
      if (jr.seen.emplace(m.var, jr.saved.size()).second) {
        auto it = std::find_if(j.saved.begin(), j.saved.end(), [&](const auto& p) { return p.first == m.var; });
        if (it != j.saved.end()) jr.saved.push_back({m.var, it->second});
      }
    }
}

namespace {

std::optional<float> Literal(const ast::Expr& e) {
  if (e.kind == ExprKind::IntLit) return float(e.ival);
  if (e.kind == ExprKind::Unary && e.op == "-" && !e.args.empty() && e.args[0]->kind == ExprKind::IntLit)
    return -float(e.args[0]->ival);
  return std::nullopt;
}

}  // namespace

std::optional<CounterLoop> MatchCounter(const ast::Stmt& s) {
  if (s.kind != StmtKind::For || !s.init || !s.expr || !s.step) return std::nullopt;
  CounterLoop c;
  const ast::Stmt& init = *s.init;
  if (init.kind == StmtKind::Decl && init.decls.size() == 1 && init.decls[0].init &&
      (init.decls[0].typeName == "int" || init.decls[0].typeName == "uint")) {
    auto a = Literal(*init.decls[0].init);
    if (!a) return std::nullopt;
    c.var = init.decls[0].name;
    c.start = int(*a);
  } else {
    return std::nullopt;
  }
  const ast::Expr& cond = *s.expr;
  if (cond.kind != ExprKind::Binary || (cond.op != "<" && cond.op != "<=") || cond.args[0]->kind != ExprKind::Ident ||
      cond.args[0]->op != c.var)
    return std::nullopt;
  c.inclusive = cond.op == "<=";
  c.bound = cond.args[1].get();
  const ast::Expr& st = *s.step;
  if ((st.kind == ExprKind::PostIncDec || st.kind == ExprKind::PreIncDec) && st.op == "++" &&
      st.args[0]->kind == ExprKind::Ident && st.args[0]->op == c.var) {
    c.step = 1;
  } else if (st.kind == ExprKind::Assign && st.op == "+=" && st.args[0]->kind == ExprKind::Ident &&
             st.args[0]->op == c.var && Literal(*st.args[1]) && *Literal(*st.args[1]) > 0) {
    c.step = int(*Literal(*st.args[1]));
  } else {
    return std::nullopt;
  }
  if (auto n = Literal(*c.bound)) {
    int end = int(*n) + (c.inclusive ? 1 : 0);
    c.trip = end > c.start ? (end - c.start + c.step - 1) / c.step : 0;
  }
  return c;
}

bool Lowerer::StructuredLoop(const ast::Stmt& s, bool unroll) {
  std::optional<CounterLoop> counter = MatchCounter(s);
  if (unroll && counter) counter->trip = unrollTrip_;  // UnrollInPass's count (a bound that folds)
  WriteSet body;
  if (!s.body.empty() && s.body[0]) CollectWrites(*s.body[0], body);
  if (counter)
    for (const std::string& n : body.names)
      if (n == counter->var) counter.reset();  // the body moves the counter: not a counted loop
  // the trip count: constant, an int uniform (i#), or only a bound (the condition is tested in the body)
  ir::LoopInfo info;
  info.loc = s.loc;
  info.hint = unroll ? ir::FlowHint::Unroll : s.attr == "loop" ? ir::FlowHint::Loop : ir::FlowHint::None;
  int uniformTrip = -1;
  if (counter && !counter->inclusive && counter->trip < 0 && counter->start == 0 && counter->step == 1 &&
      counter->bound->kind == ExprKind::Ident && !Lookup(counter->bound->op)) {
    Val b;
    if (GlobalVal(counter->bound->op, counter->bound->loc, b) && !b.IsError() && b.comps.size() == 1 &&
        (b.type.base == Base::Int || b.type.base == Base::Uint) &&
        func_.insts[b.comps[0].id].op == ir::Op::Uniform) {
      uniformTrip = func_.insts[b.comps[0].id].param;
      info.tripUniform = uniformTrip;
      info.tripUniformReg = func_.insts[b.comps[0].id].param2;
    }
  }
  bool counted = counter && (counter->trip >= 0 || uniformTrip >= 0);
  if (counted && counter->trip > 255 && !unroll) counted = false;  // an unrolled loop's count is opt::Unroll's
  if (counted) {
    if (counter->trip >= 0) info.trip = counter->trip;
    info.start = counter->start;
    info.step = counter->step;
    info.usesIndex = true;
  } else {
    info.trip = 255;  // rep's largest count; the condition breaks out earlier
    info.boundOnly = s.expr != nullptr;
  }
  scopes_.emplace_back();
  if (s.init && !counted) Statement(*s.init);
  WriteSet all = body;
  if (s.expr && !counted) CollectWrites(*s.expr, all);
  if (s.step && !counted) CollectWrites(*s.step, all);
  // A loop left to opt::Unroll: its break flag lives across the iterations (0 before the loop, only ever set), so
  // the pass's guards of the copies test it (opt/unroll.cpp MonotoneExit) as sema's unrolling tests its one flag.
  // It is made here, in the loop's scope, so Track finds it rather than an enclosing loop's "$brk".
  Var* unrollBrk = unroll ? HiddenVar("$brk", Type::Scalar(Base::Bool), s.loc) : nullptr;
  std::vector<Mirror> ms = Track(all);
  StoreMirrors(ms, s.loc);
  func_.loops.push_back(info);
  int loopId = int(func_.loops.size() - 1);
  journals_.emplace_back();
  size_t opened = func_.insts.size();
  Marker(ir::Op::Loop, {}, loopId, s.loc);
  ++structDepth_;
  if (unroll) unrollStack_.push_back({&s, opened});
  LoadMirrors(ms, s.loc);
  Frame& fr = frames_.back();
  Comp retAtTop = fr.retFlag ? fr.retFlag->comps[0] : Comp{0, 0};
  LoopCtx ctx;
  ctx.brk = unrollBrk ? unrollBrk : HiddenVar("$brk", Type::Scalar(Base::Bool), s.loc);
  ctx.structured = true;
  ctx.mirrors = ms;
  ctx.flatBase = flatDepth_;
  fr.loops.push_back(ctx);
  if (counted) {
    Var var;
    var.type = Type::Scalar(Base::Int);
    ir::Inst li;
    li.op = ir::Op::LoopIndex;
    li.width = 1;
    li.param = loopId;
    li.kind = ir::ValueKind::Int;
    li.loc = s.loc;
    func_.insts.push_back(li);
    var.comps = {{ir::ValueId(func_.insts.size() - 1), 0}};
    var.isConst = true;  // the body does not write it (checked above)
    Declared(var, counter->var, int(scopes_.size()) - 1);
    scopes_.back()[counter->var] = var;
  } else if (s.expr && s.kind != StmtKind::Do) {
    Val c = Expr(*s.expr);
    if (!c.IsError() && !c.comps.empty()) {
      c.comps.resize(1);
      Val stop = Map2(ir::Op::Sge, ConstVal(0, s.expr->loc), Map(ir::Op::Abs, c, s.expr->loc), s.expr->loc);
      Marker(ir::Op::BreakIf, {Materialize(stop, s.expr->loc)}, 0, s.expr->loc);
    }
  }
  scopes_.emplace_back();
  frames_.back().loops.back().cont = HiddenVar("$cont", Type::Scalar(Base::Bool), s.loc);
  if (!s.body.empty() && s.body[0]) Statement(*s.body[0]);
  frames_.back().loops.back().cont = nullptr;
  scopes_.pop_back();
  // end of the iteration: a break or return that happened in flattened code leaves here
  Frame& f2 = frames_.back();
  Var* brk = f2.loops.back().brk;
  std::vector<Comp> exits = {brk->comps[0]};
  if (f2.retFlag && !(f2.retFlag->comps[0] == retAtTop)) exits.push_back(f2.retFlag->comps[0]);  // a return in the body
  bool certain = false;
  std::vector<Comp> dynamic;
  for (const Comp& e : exits) {
    const ir::Inst& in = func_.insts[e.id];
    if (in.op == ir::Op::Const) certain = certain || in.f[e.c] != 0;
    else dynamic.push_back(e);
  }
  if (!certain) {
    if (s.step && !counted) Expr(*s.step);
    if (s.kind == StmtKind::Do && s.expr) {
      Val c = Expr(*s.expr);
      if (!c.IsError() && !c.comps.empty()) {
        c.comps.resize(1);
        Val stop = Map2(ir::Op::Sge, ConstVal(0, s.expr->loc), Map(ir::Op::Abs, c, s.expr->loc), s.expr->loc);
        dynamic.push_back(stop.comps[0]);
      }
    }
  }
  StoreMirrors(ms, s.loc);
  if (certain) {
    Marker(ir::Op::Break, {}, 0, s.loc);
  } else if (!dynamic.empty()) {
    Val any;
    any.type = Type::Scalar(Base::Bool);
    any.comps = {dynamic[0]};
    for (size_t k = 1; k < dynamic.size(); ++k) {
      Val v;
      v.type = any.type;
      v.comps = {dynamic[k]};
      any = Map(ir::Op::Sat, Map2(ir::Op::Add, any, v, s.loc), s.loc);
    }
    Marker(ir::Op::BreakIf, {Materialize(any, s.loc)}, 0, s.loc);
  }
  Marker(ir::Op::EndLoop, {}, 0, s.loc);
  --structDepth_;
  if (unroll) unrollStack_.pop_back();
  CloseBlock(opened);
  frames_.back().loops.pop_back();
  Journal j = std::move(journals_.back());
  journals_.pop_back();
  for (auto& [var, old] : j.saved) {
    var->comps = old.first;
    var->object = j.objectChanged.count(var) ? kAmbiguousObject : old.second;  // as after an if
  }
  CheckMirrored(j, ms, s.loc);
  // The mirrors point at variables of the loop's own scope too (the for-init `int i`): load them before that
  // scope is freed (a heap-use-after-free the fuzzer's seeds found).
  LoadMirrors(ms, s.loc);
  scopes_.pop_back();
  return true;
}

bool Lowerer::IsBoolUniform(const Val& v) {
  if (v.comps.size() != 1) return false;
  const ir::Inst& in = func_.insts[v.comps[0].id];
  return in.op == ir::Op::Uniform && func_.uniforms[size_t(in.param)].kind == ir::Uniform::Kind::Bool;
}

bool Lowerer::UniformTripCount(const ast::Stmt& s) {
  // for (int i = 0; i < n; i++) with n an int uniform (i#): the count is only known at run time
  std::optional<CounterLoop> c = MatchCounter(s);
  if (!c || c->trip >= 0 || c->start != 0 || c->step != 1 || c->inclusive || c->bound->kind != ExprKind::Ident ||
      Lookup(c->bound->op))
    return false;
  auto g = globals_.find(c->bound->op);
  return g != globals_.end() && (g->second->typeName == "int" || g->second->typeName == "uint") &&
         g->second->arraySize < 0 && !(g->second->mods & ast::kStatic);
}

bool Lowerer::WantsStructuredLoop(const ast::Stmt& s) {
  if (s.attr == "unroll") return false;
  if (!req_.dynamicFlow) {
    // static flow control only: a counted loop (rep / loop aL with a constant or i# count) whose body has no
    // break, continue or return (those need break_comp)
    std::optional<CounterLoop> c = MatchCounter(s);
    if (!c) return false;
    WriteSet w;
    if (!s.body.empty() && s.body[0]) CollectWrites(*s.body[0], w);
    for (const std::string& n : w.names)
      if (n == "$brk" || n == "$cont" || n == "$retf" || n == c->var) return false;
    if (c->trip >= 0) return s.attr == "loop" && c->trip <= 255;
    if (c->start != 0 || c->step != 1 || c->inclusive || c->bound->kind != ExprKind::Ident || Lookup(c->bound->op))
      return false;
    auto g = globals_.find(c->bound->op);  // i < n with n an int uniform (i#)
    return g != globals_.end() && (g->second->typeName == "int" || g->second->typeName == "uint") &&
           g->second->arraySize < 0 && !(g->second->mods & ast::kStatic);
  }
  if (s.attr == "loop") return true;
  if (!s.expr) return false;  // for (;;) with breaks: unrolled (and X3511 when it cannot be)
  WriteSet w;
  CollectWrites(*s.expr, w);
  if (!w.names.empty() || w.callsUser) return false;
  // fxc unrolls a loop whose condition is known at compile time: try it on the initial values (the probe's
  // writes are undone; its instructions are dead code)
  int errors = diags_.ErrorCount();
  journals_.emplace_back();
  scopes_.emplace_back();
  if (s.init) Statement(*s.init);
  Val c = Expr(*s.expr);
  Journal j = std::move(journals_.back());
  journals_.pop_back();
  for (auto& [var, old] : j.saved) {
    var->comps = old.first;
    var->object = old.second;
  }
  scopes_.pop_back();  // after the journal: it may name the init's own variables
  if (diags_.ErrorCount() != errors || c.IsError()) return false;
  return !ConstScalar(c).has_value() || c.comps.size() != 1;
}

void Lowerer::StructuredBreak(const ast::Stmt& s) {
  // break / continue directly in a structured loop body (no flattened condition in between)
  Frame& fr = frames_.back();
  LoopCtx& l = fr.loops.back();
  if (s.kind == StmtKind::Break) {
    StoreMirrors(l.mirrors, s.loc);
    Marker(ir::Op::Break, {}, 0, s.loc);
    // the rest of this block is unreachable: the flag makes it dead; the loop's end sees a constant and the
    // enclosing if restores the flag's value from before the branch
    SetFlag(l.brk, s.loc);
  } else {
    SetFlag(l.cont, s.loc);
  }
}

}  // namespace hlslc::sema

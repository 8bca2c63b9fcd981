// The desugaring of `switch` (see switch_lower.h). fxc flattens a switch on SM2/3 into a chain of compares; so
// does hlslc, in one of two forms:
//
// 1. An if / else-if chain of equality tests, the default section (wherever it is) the last else:
//      int $swN = sel; if ($swN == 1 || $swN == 2) { A } else if ($swN == 3) { B } else { D }
//    A section that falls through into the next (it does not end in a break or a return) runs the next
//    sections' statements too: its branch holds copies of them, up to the first section that ends, each
//    section in a block of its own (declarations of one section stay invisible in the next, as in the loop
//    form). `case 0: r += A; case 1: r += B; break;` is `if (sel == 0) { {r += A;} {r += B;} } else if
//    (sel == 1) { {r += B;} }`. This is the form whenever every break that leaves the switch is the last
//    statement of its section and the copies stay small (kMaxCopiedNodes, kCopySlack).
// 2. Otherwise (a break inside an if of a section, or too much to copy) a loop that runs once, so that break
//    leaves it:
//      do { int $swN = sel; bool $swonN = false; bool $swdefN = !(sel == 1 || sel == 2);
//           bool $swdoneN = false;
//           $swonN = $swonN || $swN == 1 || $swN == 2;  if ($swonN && !$swdoneN) { A; $swdoneN = true; }
//           $swonN = $swonN || $swdefN;                 if ($swonN && !$swdoneN) { B; } } while (false);
//    ([unroll]). A section's last `break` sets $swdoneN (the sections stay a flat sequence); a break elsewhere
//    leaves the loop. A section without a break falls through into the next one ($swonN stays 1). A continue in a section (not
//    in a loop of its own) continues the enclosing loop: it becomes `{ $swcN = true; break; }` and
//    `if ($swcN) continue;` follows the switch.
// An attribute on the switch ([branch], [flatten], [forcecase], [call]) is dropped by the parser: the ifs follow
// the profile's and /Gf* policy.
#include "compiler/parse/switch_lower.h"

#include <fmt/format.h>

#include <algorithm>

namespace hlslc::parse_detail {

using namespace ast;

namespace {

// Copies for fallthrough (form 1) are bounded: past kMaxCopiedNodes syntax nodes, or half the switch's own
// nodes plus kCopySlack, the loop form is used: copies never grow a unit by much, and long fallthrough chains
// (each section copied into every one before it) cost less as the loop, which shares their statements. On 120
// random switches (fallthrough, nested switches, returns) this is 22% fewer ps_3_0 slots than before it (the
// loop form for every fallthrough), the same values, 4 of them worse (by at most 13%).
constexpr size_t kMaxCopiedNodes = 4096, kCopySlack = 16;
// The chain nests one if per section: past this many sections (the parser's statement nesting limit is 1024)
// the loop form, whose sections are a flat sequence, keeps every later recursion shallow.
constexpr size_t kMaxChainSections = 512;

void Add(Expr& parent, ExprPtr child) {
  parent.height = std::max(parent.height, child->height + 1);
  parent.args.push_back(std::move(child));
}
ExprPtr Binop(const char* op, ExprPtr a, ExprPtr b, SourceLoc loc) {
  auto e = MakeExpr(ExprKind::Binary, loc, op);
  Add(*e, std::move(a));
  Add(*e, std::move(b));
  return e;
}
// `a || b || ...` as a balanced tree: the height grows with the log of the number of labels.
ExprPtr AnyOf(std::vector<ExprPtr>& terms, size_t lo, size_t hi, SourceLoc loc) {
  if (hi - lo == 1) return std::move(terms[lo]);
  size_t mid = lo + (hi - lo) / 2;
  return Binop("||", AnyOf(terms, lo, mid, loc), AnyOf(terms, mid, hi, loc), loc);
}
ExprPtr BoolLit(bool v, SourceLoc loc) {
  auto e = MakeExpr(ExprKind::BoolLit, loc);
  e->ival = v;
  return e;
}

ExprPtr Clone(const Expr& e) {
  auto c = std::make_unique<Expr>();
  c->kind = e.kind;
  c->loc = e.loc;
  c->op = e.op;
  c->fval = e.fval;
  c->ival = e.ival;
  c->halfLit = e.halfLit;
  c->height = e.height;
  for (const auto& a : e.args) c->args.push_back(Clone(*a));
  return c;
}
ExprPtr CloneOpt(const ExprPtr& e) { return e ? Clone(*e) : nullptr; }

VarDecl CloneDecl(const VarDecl& d) {
  VarDecl c;
  c.mods = d.mods;
  c.typeName = d.typeName;
  c.typeLoc = d.typeLoc;
  c.name = d.name;
  c.loc = d.loc;
  c.arraySize = d.arraySize;
  c.arraySizeExpr = CloneOpt(d.arraySizeExpr);
  for (const auto& x : d.innerDims) c.innerDims.push_back(Clone(*x));
  c.semantic = d.semantic;
  c.semLoc = d.semLoc;
  c.reg = d.reg;
  c.regLoc = d.regLoc;
  for (const Annotation& a : d.annotations) c.annotations.push_back({a.type, a.name, a.loc, CloneOpt(a.value)});
  c.init = CloneOpt(d.init);
  c.samplerState = d.samplerState;
  for (const StateAssign& s : d.states) {
    StateAssign t;
    t.name = s.name;
    t.index = s.index;
    t.loc = s.loc;
    t.value = CloneOpt(s.value);
    t.isRef = s.isRef;
    t.refName = s.refName;
    t.isCompile = s.isCompile;
    t.profile = s.profile;
    t.profileLoc = s.profileLoc;
    t.func = s.func;
    t.funcLoc = s.funcLoc;
    for (const auto& a : s.compileArgs) t.compileArgs.push_back(Clone(*a));
    c.states.push_back(std::move(t));
  }
  c.packRowMajor = d.packRowMajor;
  return c;
}

StmtPtr CloneStmt(const Stmt& s) {
  auto c = std::make_unique<Stmt>();
  c->kind = s.kind;
  c->loc = s.loc;
  for (const VarDecl& d : s.decls) c->decls.push_back(CloneDecl(d));
  c->expr = CloneOpt(s.expr);
  c->step = CloneOpt(s.step);
  if (s.init) c->init = CloneStmt(*s.init);
  for (const auto& b : s.body) c->body.push_back(b ? CloneStmt(*b) : nullptr);
  c->attr = s.attr;
  c->attrArg = s.attrArg;
  c->attrLoc = s.attrLoc;
  return c;
}

size_t Nodes(const Expr* e) {
  if (!e) return 0;
  size_t n = 1;
  for (const auto& a : e->args) n += Nodes(a.get());
  return n;
}
size_t Nodes(const Stmt* s) {
  if (!s) return 0;
  size_t n = 1 + Nodes(s->expr.get()) + Nodes(s->step.get()) + Nodes(s->init.get());
  for (const VarDecl& d : s->decls) n += 1 + Nodes(d.init.get());
  for (const auto& b : s->body) n += Nodes(b.get());
  return n;
}

// A break in `s` that would leave the switch `s` is in (not one of a loop inside it).
bool HasSwitchBreak(const Stmt& s) {
  if (s.kind == StmtKind::Break) return true;
  if (s.kind != StmtKind::Block && s.kind != StmtKind::If) return false;
  for (const auto& b : s.body)
    if (b && HasSwitchBreak(*b)) return true;
  return false;
}
bool Ends(const std::vector<StmtPtr>& b) {
  return !b.empty() && (b.back()->kind == StmtKind::Break || b.back()->kind == StmtKind::Return);
}

// Form 1 is possible: every break that leaves the switch is the last statement of its section, and the copies
// fallthrough needs stay within the bound.
bool IfChainSwitch(const std::vector<SwitchSection>& sections) {
  if (sections.size() > kMaxChainSections) return false;
  for (const SwitchSection& sec : sections) {
    const auto& b = sec.body;
    for (size_t k = 0; k < b.size(); ++k)
      if ((k + 1 < b.size() || b[k]->kind != StmtKind::Break) && HasSwitchBreak(*b[k])) return false;
  }
  size_t own = 0;
  for (const SwitchSection& sec : sections) {
    for (const auto& v : sec.values) own += Nodes(v.get());
    for (const auto& st : sec.body) own += Nodes(st.get());
  }
  const size_t bound = std::min(kMaxCopiedNodes, own / 2 + kCopySlack);
  size_t copied = 0;
  for (size_t i = 0; i < sections.size(); ++i)
    for (size_t j = i; !Ends(sections[j].body) && j + 1 < sections.size(); ++j)
      for (const auto& st : sections[j + 1].body)
        if ((copied += Nodes(st.get())) > bound) return false;
  return true;
}

// Rewrites each continue of the switch (not one of a loop inside it) in `s` as `{ flag = true; break; }`;
// true when there was one (`loc`: the first one's place).
bool ContinueToFlag(StmtPtr& s, const std::string& flag, SourceLoc& loc, bool seen) {
  if (!s) return false;
  if (s->kind == StmtKind::Continue) {
    if (!seen) loc = s->loc;
    SourceLoc at = s->loc;
    auto set = std::make_unique<Stmt>();
    set->kind = StmtKind::Expr;
    set->loc = at;
    auto assign = MakeExpr(ExprKind::Assign, at, "=");
    Add(*assign, MakeExpr(ExprKind::Ident, at, flag));
    Add(*assign, BoolLit(true, at));
    set->expr = std::move(assign);
    auto brk = std::make_unique<Stmt>();
    brk->kind = StmtKind::Break;
    brk->loc = at;
    s->kind = StmtKind::Block;
    s->body.push_back(std::move(set));
    s->body.push_back(std::move(brk));
    return true;
  }
  if (s->kind != StmtKind::Block && s->kind != StmtKind::If) return false;
  bool any = false;
  for (auto& b : s->body) any |= ContinueToFlag(b, flag, loc, seen || any);
  return any;
}

StmtPtr Block(SourceLoc loc) {
  auto b = std::make_unique<Stmt>();
  b->kind = StmtKind::Block;
  b->loc = loc;
  return b;
}

}  // namespace

StmtPtr LowerSwitch(SwitchParts parts, StmtPtr s) {
  const SourceLoc loc = parts.loc;
  std::vector<SwitchSection>& sections = parts.sections;
  const int id = parts.id;
  std::string selName = fmt::format("$sw{}", id), onName = fmt::format("$swon{}", id),
              defName = fmt::format("$swdef{}", id), contName = fmt::format("$swc{}", id);
  auto ident = [&](const std::string& n) { return MakeExpr(ExprKind::Ident, loc, n); };
  auto block = Block(loc);
  auto makeDecl = [&](const char* type, const std::string& name, ExprPtr init) {
    auto d = std::make_unique<Stmt>();
    d->kind = StmtKind::Decl;
    d->loc = loc;
    VarDecl v;
    v.typeName = type;
    v.typeLoc = v.loc = loc;
    v.name = name;
    v.init = std::move(init);
    d->decls.push_back(std::move(v));
    return d;
  };
  auto decl = [&](const char* type, const std::string& name, ExprPtr init) {
    block->body.push_back(makeDecl(type, name, std::move(init)));
  };
  decl("int", selName, std::move(parts.selector));
  if (IfChainSwitch(sections)) {
    // Each section's branch: its statements, then (while it falls through) copies of the next sections'.
    std::vector<StmtPtr> branch(sections.size());
    for (size_t i = sections.size(); i-- > 0;) {
      branch[i] = Block(sections[i].loc);
      for (size_t j = i + 1; !Ends(sections[i].body) && j < sections.size(); ++j) {
        auto part = Block(sections[j].loc);
        for (const auto& st : sections[j].body) part->body.push_back(CloneStmt(*st));
        if (!part->body.empty() && part->body.back()->kind == StmtKind::Break) part->body.pop_back();
        branch[i]->body.push_back(std::move(part));
        if (Ends(sections[j].body)) break;
      }
    }
    for (size_t i = 0; i < sections.size(); ++i) {
      auto own = Block(sections[i].loc);
      own->body = std::move(sections[i].body);
      if (!own->body.empty() && own->body.back()->kind == StmtKind::Break) own->body.pop_back();
      if (branch[i]->body.empty()) {
        branch[i] = std::move(own);
      } else {
        branch[i]->body.insert(branch[i]->body.begin(), std::move(own));
      }
    }
    std::vector<size_t> order;  // the default section (wherever it is) is the last else
    for (size_t i = 0; i < sections.size(); ++i)
      if (!sections[i].isDefault) order.push_back(i);
    for (size_t i = 0; i < sections.size(); ++i)
      if (sections[i].isDefault) order.push_back(i);
    StmtPtr chain;
    for (size_t k = order.size(); k-- > 0;) {
      SwitchSection& sec = sections[order[k]];
      if (sec.isDefault) {
        chain = std::move(branch[order[k]]);
        continue;
      }
      std::vector<ExprPtr> eqs;
      for (auto& v : sec.values) {
        SourceLoc vl = v->loc;
        eqs.push_back(Binop("==", ident(selName), std::move(v), vl));
      }
      auto iff = std::make_unique<Stmt>();
      iff->kind = StmtKind::If;
      iff->loc = sec.loc;
      iff->expr = AnyOf(eqs, 0, eqs.size(), sec.loc);
      iff->body.push_back(std::move(branch[order[k]]));
      if (chain) iff->body.push_back(std::move(chain));
      chain = std::move(iff);
    }
    if (chain) block->body.push_back(std::move(chain));
    s->kind = StmtKind::Block;
    s->loc = loc;
    s->body.push_back(std::move(block));
    return s;
  }
  SourceLoc contLoc;
  bool anyContinue = false;
  for (SwitchSection& sec : sections)
    for (auto& st : sec.body) anyContinue |= ContinueToFlag(st, contName, contLoc, anyContinue);
  decl("bool", onName, BoolLit(false, loc));
  // A section's last statement `break` sets $swdoneN instead, and every section's if tests it: the sections stay
  // a flat sequence (a real break guards the rest of the loop body, one more nesting level per section).
  const std::string doneName = fmt::format("$swdone{}", id);
  bool anyDone = false;
  for (const SwitchSection& sec : sections)
    anyDone = anyDone || (!sec.body.empty() && sec.body.back()->kind == StmtKind::Break);
  if (anyDone) decl("bool", doneName, BoolLit(false, loc));
  if (parts.haveDefault) {
    std::vector<ExprPtr> eqs;
    for (const SwitchSection& sec : sections)
      for (const auto& v : sec.values) eqs.push_back(Binop("==", ident(selName), Clone(*v), v->loc));
    ExprPtr def = BoolLit(true, loc);
    if (!eqs.empty()) {
      def = MakeExpr(ExprKind::Unary, loc, "!");
      Add(*def, AnyOf(eqs, 0, eqs.size(), loc));
    }
    decl("bool", defName, std::move(def));
  }
  for (SwitchSection& sec : sections) {
    std::vector<ExprPtr> terms;
    terms.push_back(ident(onName));
    for (auto& v : sec.values) {
      SourceLoc vl = v->loc;
      terms.push_back(Binop("==", ident(selName), std::move(v), vl));
    }
    if (sec.isDefault) terms.push_back(ident(defName));
    ExprPtr cond = AnyOf(terms, 0, terms.size(), sec.loc);
    auto set = std::make_unique<Stmt>();
    set->kind = StmtKind::Expr;
    set->loc = sec.loc;
    auto assign = MakeExpr(ExprKind::Assign, sec.loc, "=");
    Add(*assign, ident(onName));
    Add(*assign, std::move(cond));
    set->expr = std::move(assign);
    block->body.push_back(std::move(set));
    auto then = Block(sec.loc);
    then->body = std::move(sec.body);
    if (!then->body.empty() && then->body.back()->kind == StmtKind::Break) {
      SourceLoc at = then->body.back()->loc;
      then->body.back()->kind = StmtKind::Expr;
      auto done = MakeExpr(ExprKind::Assign, at, "=");
      Add(*done, MakeExpr(ExprKind::Ident, at, doneName));
      Add(*done, BoolLit(true, at));
      then->body.back()->expr = std::move(done);
    }
    auto iff = std::make_unique<Stmt>();
    iff->kind = StmtKind::If;
    iff->loc = sec.loc;
    iff->expr = ident(onName);
    if (anyDone) {
      auto notDone = MakeExpr(ExprKind::Unary, sec.loc, "!");
      Add(*notDone, ident(doneName));
      iff->expr = Binop("&&", std::move(iff->expr), std::move(notDone), sec.loc);
    }
    iff->body.push_back(std::move(then));
    block->body.push_back(std::move(iff));
  }
  s->kind = StmtKind::Do;
  s->loc = loc;
  s->expr = BoolLit(false, loc);
  s->body.push_back(std::move(block));
  s->attr = "unroll";
  s->attrLoc = loc;
  if (!anyContinue) return s;
  auto outer = Block(loc);
  outer->body.push_back(makeDecl("bool", contName, BoolLit(false, loc)));
  outer->body.push_back(std::move(s));
  auto cont = std::make_unique<Stmt>();
  cont->kind = StmtKind::Continue;
  cont->loc = contLoc;
  auto iff = std::make_unique<Stmt>();
  iff->kind = StmtKind::If;
  iff->loc = contLoc;
  iff->expr = MakeExpr(ExprKind::Ident, contLoc, contName);
  iff->body.push_back(std::move(cont));
  outer->body.push_back(std::move(iff));
  return outer;
}

}  // namespace hlslc::parse_detail

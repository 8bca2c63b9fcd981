// Loop unrolling: a Loop whose LoopInfo::hint is Unroll (the front end's counted loops, sema/unroll_loop.cpp), and
// every Loop on a target without flow control, is replaced by `trip` copies of its body, LoopIndex by the constant
// `start + k * step` of copy k. Loads and Stores of the loop's variables stay for promote, which makes values of
// them in straight-line code; between markers (a function that keeps other flow control) they are forwarded here.
// While copying, what the constant counter decides is folded at once, as the front end's own unrolling folds it:
//   - an operation whose arguments are all constants becomes a constant (ir::Evaluate, this target's rules);
//   - an If on a constant condition keeps only the taken block (the front end's If hint Flatten on a counter-only
//     condition, but any If);
//   - a Lrp marked ir::kLrpPick / ir::kLrpSelect on a constant 0/1 weight is the picked operand;
//   - UniformIndexed at a constant index is the Uniform register; Load/Store at a constant index the element.
// A Break of the loop that every copy reaches where it is (not inside an If kept as an If, a BreakIf on a constant)
// ends the copies there. A Break under a run-time condition (a BreakIf on a run-time value, a Break inside an If
// that stays an If in the copy) is an exit flag: the loop gets a variable `$brk` (0 before the copies), the exit
// sets it (`If c [Flatten] { store $brk, 1 }`, a Break inside an If stores 1 there), and the rest of the copy
// from there, and every later copy, runs under a guard `If 1 - $brk [Flatten]` (the form of the front end's guards
// after a flattened break, continue or return; opt::Flatten merges them). So continue, return and run-time breaks,
// which the front end expresses with flags and BreakIfs, unroll too. A loop that cannot be unrolled is left as it
// is: a run-time trip count (an int uniform), a bound-only loop, and a count above 1024, which is X3511 (fxc's limit,
// as the front end's). Unrolling stops with X3511 at the outermost loop being unrolled once the copies of one
// function pass kMaxInsts instructions (nested loops of 1024 x 1024 iterations: "unrolled loop is too large").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

constexpr int kMaxUnroll = 1024;
// Instructions the copies of one function may reach: far above what any profile can hold once folded (SM3 allows
// at most 32768 instruction slots), small enough to stay quick and in bounded memory.
constexpr size_t kMaxInsts = size_t(1) << 18;
constexpr ir::ValueId kNone = ~ir::ValueId(0);

class Unroller {
 public:
  Unroller(ir::Function& f, const PassContext& ctx) : f_(f), ctx_(ctx), bm_(ir::MapBlocks(f)) {
    eval_ = EvalTargetOf(ctx);
    map_.assign(f.insts.size(), kNone);
    index_.assign(f.loops.size(), kNone);
    loopMap_.assign(f.loops.size(), -1);
    loopDepth_.assign(f.loops.size(), 0);
    exitVar_.assign(f.loops.size(), -1);
    guardVar_.assign(f.loops.size(), -1);
    known_.resize(f.vars.size());
    for (size_t v = 0; v < f.vars.size(); ++v) known_[v].assign(size_t(std::max(1, f.vars[v].elements)), kNone);
    exitMaybe_.assign(f.loops.size(), false);
    out_.insts.reserve(f.insts.size() * 2);
  }

  // Whether the Loop marker at `i` is unrolled here (reports X3511 for a count past the limit).
  bool Wanted(size_t i) {
    const ir::LoopInfo& l = f_.loops[size_t(f_.insts[i].param)];
    if (!(l.hint == ir::FlowHint::Unroll || !ctx_.target.keepFlowControl)) return false;
    if (l.tripUniform >= 0 || l.boundOnly || tooLarge_) return false;
    if (l.trip > kMaxUnroll) {
      if (ctx_.diags)
        ctx_.diags->Error(l.loc, 3511,
                          fmt::format("unable to unroll loop, loop does not appear to terminate in a timely manner "
                                      "({} iterations)",
                                      kMaxUnroll));
      return false;
    }
    return true;
  }

  // Done: the range is copied. Broke: a Break of the loop being unrolled was reached in every case (a constant
  // condition, not inside an If copied as an If), so its copies end here.
  enum class Result { Done, Broke };
  Result Copy(size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead) continue;
      if (in.op == ir::Op::Loop && Wanted(i)) {
        const ir::LoopInfo& l = f_.loops[size_t(in.param)];
        const size_t loop = size_t(in.param);
        size_t end = size_t(bm_.match[i]);
        OpenPendingGuard();
        const bool outermost = unrolling_ == 0;
        const size_t mark = out_.insts.size(), levelsMark = levels_.size(), loopsMark = loops_.size();
        ++unrolling_;
        guardVar_[loop] = MonotoneExit(i, end);
        if (guardVar_[loop] < 0 && HasOwnBreak(i, end)) {  // the exit flag of its run-time breaks, 0 before the copies
          exitVar_[loop] = NewExitVar(l.loc);
          StoreConst(exitVar_[loop], 0, l.loc);
        }
        exitMaybe_[loop] = false;
        int depth = keptDepth_;
        Result r = Result::Done;
        for (int k = 0; k < l.trip && r == Result::Done; ++k) {
          if (out_.insts.size() > kMaxInsts) {
            tooLarge_ = true;
            break;
          }
          ir::Inst c;
          c.op = ir::Op::Const;
          c.width = 1;
          c.kind = ir::ValueKind::Int;
          c.f = {float(l.start + k * l.step), 0, 0, 0};
          c.loc = l.loc;
          index_[loop] = Emit(std::move(c));
          loopDepth_[loop] = depth;
          levels_.push_back({int(loop), 0, exitMaybe_[loop]});
          r = Copy(i + 1, end);
          CloseGuards();
          levels_.pop_back();
          if (tooLarge_) break;
        }
        index_[loop] = kNone;
        exitVar_[loop] = -1;
        guardVar_[loop] = -1;
        --unrolling_;
        i = end;
        changed_ = true;
        if (tooLarge_) {
          if (!outermost) return Result::Broke;  // unwinds to the outermost loop being unrolled
          // the compile fails: the copies go (the IR stays valid), the loop is reported
          out_.insts.resize(mark);
          ForgetKnown();
          levels_.resize(levelsMark);
          loops_.resize(loopsMark);
          keptDepth_ = depth;
          if (ctx_.diags)
            ctx_.diags->Error(l.loc, 3511,
                              fmt::format("unable to unroll loop, unrolled loop is too large (more than {} "
                                          "instructions)",
                                          kMaxInsts));
        }
        continue;
      }
      if (in.op == ir::Op::If) {
        const ir::Inst& c = out_.insts[map_[in.args[0]]];
        if (c.op == ir::Op::Const) {
          int els = bm_.elseOf[i];
          size_t end = size_t(bm_.match[i]);
          Result r = Result::Done;
          if (c.f[0] != 0) r = Copy(i + 1, els >= 0 ? size_t(els) : end);
          else if (els >= 0) r = Copy(size_t(els) + 1, end);
          if (r != Result::Done) return r;
          i = end;
          changed_ = true;
          continue;
        }
        OpenPendingGuard();
        ++keptDepth_;
      }
      if (in.op == ir::Op::Else || in.op == ir::Op::EndIf) {  // of an If copied as an If
        CloseGuards();  // the guards opened in the block end with it
        Level& lv = levels_.back();
        lv.pending = false;
        ir::Inst n = in;
        Emit(std::move(n));
        ForgetKnown();
        if (in.op == ir::Op::Else) {
          lv.exitedThen = lv.exited;
          lv.exited = false;
          continue;
        }
        const bool exited = lv.exited || lv.exitedThen;
        levels_.pop_back();
        --keptDepth_;
        if (exited) {  // an exit in the If: the rest of the enclosing block runs under a guard
          levels_.back().pending = true;
          levels_.back().exited = true;
        }
        continue;
      }
      if (in.op == ir::Op::Break || in.op == ir::Op::BreakIf) {
        int p = bm_.parent[i];
        while (p >= 0 && f_.insts[size_t(p)].op != ir::Op::Loop) p = bm_.parent[size_t(p)];
        size_t loop = size_t(f_.insts[size_t(p)].param);
        if (index_[loop] != kNone) {  // a break of a loop being unrolled
          const bool constCond = in.op == ir::Op::Break || out_.insts[map_[in.args[0]]].op == ir::Op::Const;
          if (in.op == ir::Op::BreakIf && constCond && out_.insts[map_[in.args[0]]].f[0] == 0)
            continue;  // breakif 0
          if (constCond && keptDepth_ == loopDepth_[loop]) return Result::Broke;
          // a run-time exit: the flag, then the rest under its guard
          OpenPendingGuard();
          const SourceLoc& loc = in.loc;
          if (guardVar_[loop] >= 0) {
            // the condition is a flag the body only sets (a return's $retf): the guards test it, nothing to store
          } else if (constCond) {
            StoreConst(exitVar_[loop], 1, loc);
          } else {
            ir::Inst m;
            m.op = ir::Op::If;
            m.width = 1;
            ir::ValueId cond = map_[in.args[0]];
            if (!ZeroOne(cond, 0))  // BreakIf breaks on c != 0; an If [Flatten] merges a 0/1 condition
              cond = EmitOp(ir::Op::Slt, 1, {EmitConst(0, loc), EmitOp(ir::Op::Abs, 1, {cond}, loc)}, loc);
            m.args = {cond};
            m.param = int(ir::FlowHint::Flatten);
            m.loc = loc;
            Emit(std::move(m));
            StoreConst(exitVar_[loop], 1, loc);
            ir::Inst e;
            e.op = ir::Op::EndIf;
            e.width = 1;
            e.loc = loc;
            Emit(std::move(e));
            known_[size_t(exitVar_[loop])][0] = kNone;  // merged after the If
          }
          exitMaybe_[loop] = true;
          levels_.back().pending = true;
          levels_.back().exited = true;
          continue;
        }
      }
      if (!(in.op == ir::Op::EndLoop)) OpenPendingGuard();
      ir::Inst n = in;
      for (ir::ValueId& a : n.args) a = map_[a];
      if (n.op == ir::Op::Loop) {  // a loop kept inside a copied body: its own LoopInfo per copy
        levels_.push_back({-1, 0, false});
        loopMap_[size_t(in.param)] = int(loops_.size());
        loops_.push_back(f_.loops[size_t(in.param)]);
        n.param = loopMap_[size_t(in.param)];
      } else if (n.op == ir::Op::LoopIndex) {
        if (index_[size_t(in.param)] != kNone) {
          map_[i] = index_[size_t(in.param)];
          continue;
        }
        n.param = loopMap_[size_t(in.param)];
      }
      if (n.op == ir::Op::EndLoop) levels_.pop_back();
      if (n.op == ir::Op::If) levels_.push_back({levels_.back().loop, 0, false});
      ir::ValueId folded = Fold(n);
      if (folded != kNone) {
        map_[i] = folded;
        continue;
      }
      if (n.op == ir::Op::Load && n.args.empty() && known_[size_t(n.param)][size_t(n.param2)] != kNone) {
        map_[i] = known_[size_t(n.param)][size_t(n.param2)];  // the value the copy stored: its decisions fold
        continue;
      }
      const ir::Op op = n.op;
      const int var = n.param, elem = n.param2;
      const bool constElem = n.op == ir::Op::Load ? n.args.empty() : n.args.size() == 1;
      const ir::ValueId stored = n.op == ir::Op::Store ? n.args[0] : kNone;
      map_[i] = Emit(std::move(n));
      if (op == ir::Op::Load && constElem) known_[size_t(var)][size_t(elem)] = map_[i];
      if (op == ir::Op::Store) {
        if (constElem) known_[size_t(var)][size_t(elem)] = stored;
        else std::fill(known_[size_t(var)].begin(), known_[size_t(var)].end(), kNone);
      }
      if (ir::IsMarker(op) && op != ir::Op::If) ForgetKnown();  // entering a then-block keeps what is known
    }
    return Result::Done;
  }

  void Finish() {
    out_.stage = f_.stage;
    f_.insts = std::move(out_.insts);
    f_.loops = std::move(loops_);
  }
  bool Changed() const { return changed_; }

 private:
  ir::ValueId Emit(ir::Inst in) {
    out_.insts.push_back(std::move(in));
    return ir::ValueId(out_.insts.size() - 1);
  }
  ir::ValueId EmitOp(ir::Op op, int width, ir::ArgList args, const SourceLoc& loc) {
    ir::Inst in;
    in.op = op;
    in.width = uint8_t(width);
    in.args = std::move(args);
    in.loc = loc;
    return Emit(std::move(in));
  }
  ir::ValueId EmitConst(float v, const SourceLoc& loc) {
    ir::Inst c;
    c.op = ir::Op::Const;
    c.width = 1;
    c.f = {v, 0, 0, 0};
    c.loc = loc;
    return Emit(std::move(c));
  }
  void StoreConst(int var, float v, const SourceLoc& loc) {
    ir::ValueId c = EmitConst(v, loc);
    ir::Inst st;
    st.op = ir::Op::Store;
    st.width = 1;
    st.args = {c};
    st.param = var;
    st.loc = loc;
    Emit(std::move(st));
    if (size_t(var) < known_.size()) known_[size_t(var)][0] = c;
  }
  int NewExitVar(const SourceLoc& loc) {
    ir::VarInfo v;
    v.name = "$brk";  // an exit flag for opt::Flatten's merges (0/1, only ever set)
    v.width = 1;
    v.kind = ir::ValueKind::Bool;
    v.loc = loc;
    f_.vars.push_back(v);
    known_.emplace_back(1, kNone);
    return int(f_.vars.size() - 1);
  }
  // Whether the value is 0 or 1 (the front end's conditions: comparisons, exit flags and their combinations).
  bool ZeroOne(ir::ValueId v, int depth) const {
    const ir::Inst& in = out_.insts[v];
    if (in.width != 1 || depth > 8) return false;
    switch (in.op) {
      case ir::Op::Const: return in.f[0] == 0 || in.f[0] == 1;
      case ir::Op::Slt:
      case ir::Op::Sge: return true;
      case ir::Op::Load: {
        const std::string& n = f_.vars[size_t(in.param)].name;
        return f_.vars[size_t(in.param)].kind == ir::ValueKind::Bool || n.rfind("$brk", 0) == 0 ||
               n.rfind("$cont", 0) == 0 || n.rfind("$retf", 0) == 0;
      }
      case ir::Op::Sat:
        if (out_.insts[in.args[0]].op == ir::Op::Add)
          return ZeroOne(out_.insts[in.args[0]].args[0], depth + 1) &&
                 ZeroOne(out_.insts[in.args[0]].args[1], depth + 1);
        return ZeroOne(in.args[0], depth + 1);
      case ir::Op::Max:
      case ir::Op::Min:
      case ir::Op::Mul: return ZeroOne(in.args[0], depth + 1) && ZeroOne(in.args[1], depth + 1);
      default: return false;
    }
  }
  // The flag variable F when every exit of the loop (Loop marker at `from`, EndLoop at `to`) is `breakif load F`
  // and the body only sets F (every Store of it stores 1 or a Load of it: a return's $retf, or the $brk the front
  // end keeps across the iterations of a loop it leaves here; a kept loop's $brk is reset every iteration): the guards of the copies can test F itself, so no exit flag of the loop
  // is needed (its merges would cost a select per copy). -1 otherwise.
  int MonotoneExit(size_t from, size_t to) const {
    int var = -1, nested = 0;
    for (size_t i = from + 1; i < to; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead) continue;
      if (in.op == ir::Op::Loop) ++nested;
      if (in.op == ir::Op::EndLoop) --nested;
      if (nested > 0) continue;
      if (in.op == ir::Op::Break) return -1;
      if (in.op == ir::Op::BreakIf) {
        const ir::Inst& c = f_.insts[in.args[0]];
        if (c.op != ir::Op::Load || !c.args.empty() || (var >= 0 && c.param != var)) return -1;
        var = c.param;
      }
    }
    if (var < 0) return -1;
    const ir::VarInfo& vi = f_.vars[size_t(var)];
    if (vi.width != 1 || vi.elements != 1 || !(vi.name.rfind("$retf", 0) == 0 || vi.name.rfind("$brk", 0) == 0))
      return -1;
    for (size_t i = from + 1; i < to; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead || in.op != ir::Op::Store || in.param != var) continue;
      const ir::Inst& v = f_.insts[in.args[0]];
      bool one = v.op == ir::Op::Const && v.f[0] == 1;
      bool same = v.op == ir::Op::Load && v.param == var && v.args.empty();
      if (!(one || same) || in.args.size() != 1) return -1;
    }
    return var;
  }
  // Whether the body (Loop marker at `from`, EndLoop at `to`) holds a Break/BreakIf of this loop.
  bool HasOwnBreak(size_t from, size_t to) const {
    int nested = 0;
    for (size_t i = from + 1; i < to; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead) continue;
      if (in.op == ir::Op::Loop) ++nested;
      if (in.op == ir::Op::EndLoop) --nested;
      if (nested == 0 && (in.op == ir::Op::Break || in.op == ir::Op::BreakIf)) return true;
    }
    return false;
  }
  // The guard of the current block after a run-time exit: If 1 - $brk [Flatten], opened before the next
  // instruction copied into the block (so a block that ends right after the exit gets none).
  void OpenPendingGuard() {
    Level& lv = levels_.back();
    if (!lv.pending) return;
    lv.pending = false;
    if (lv.loop < 0) return;
    const int var = guardVar_[size_t(lv.loop)] >= 0 ? guardVar_[size_t(lv.loop)] : exitVar_[size_t(lv.loop)];
    if (var < 0) return;
    const SourceLoc& loc = f_.loops[size_t(lv.loop)].loc;
    ir::Inst ld;
    ld.op = ir::Op::Load;
    ld.width = 1;
    ld.param = var;
    ld.kind = ir::ValueKind::Bool;
    ld.loc = loc;
    ir::ValueId x = Emit(std::move(ld));
    ir::ValueId alive = EmitOp(ir::Op::Add, 1, {EmitConst(1, loc), EmitOp(ir::Op::Neg, 1, {x}, loc)}, loc);
    out_.insts[alive].kind = ir::ValueKind::Bool;
    ir::Inst m;
    m.op = ir::Op::If;
    m.width = 1;
    m.args = {alive};
    m.param = int(ir::FlowHint::Flatten);
    m.loc = loc;
    Emit(std::move(m));
    ++lv.guards;
  }
  void ForgetKnown() {
    for (auto& k : known_) std::fill(k.begin(), k.end(), kNone);
  }
  void CloseGuards() {
    Level& lv = levels_.back();
    if (lv.guards > 0) ForgetKnown();
    for (; lv.guards > 0; --lv.guards) {
      ir::Inst e;
      e.op = ir::Op::EndIf;
      e.width = 1;
      e.loc = lv.loop >= 0 ? f_.loops[size_t(lv.loop)].loc : SourceLoc{};
      Emit(std::move(e));
    }
  }
  bool IsConst(ir::ValueId v) const { return out_.insts[v].op == ir::Op::Const; }
  // The folds that make a copy equal the front end's unrolling (see the top of the file); kNone: emit `n` as it
  // is (possibly rewritten in place).
  ir::ValueId Fold(ir::Inst& n) {
    if (n.op == ir::Op::Lrp && n.param != 0 && IsConst(n.args[0])) {
      const ir::Inst& w = out_.insts[n.args[0]];
      bool allConst = IsConst(n.args[1]) && IsConst(n.args[2]);
      bool uniform = true;
      for (int k = 1; k < w.width; ++k) uniform = uniform && w.f[size_t(k)] == w.f[0];
      if (uniform && (w.f[0] == 0 || w.f[0] == 1) && !(n.param == ir::kLrpSelect && allConst)) {
        ir::ValueId pick = w.f[0] == 1 ? n.args[1] : n.args[2];
        if (out_.insts[pick].width == n.width) return pick;
      }
    }
    if (n.op == ir::Op::UniformIndexed && IsConst(n.args[0])) {
      float x = out_.insts[n.args[0]].f[0];
      int reg = n.param2 + int(x);
      if (x == std::floor(x) && reg >= 0 && reg < f_.uniforms[size_t(n.param)].regCount) {
        n.op = ir::Op::Uniform;
        n.param2 = reg;
        n.args.clear();
      }
      return kNone;
    }
    if ((n.op == ir::Op::Load && n.args.size() == 1) || (n.op == ir::Op::Store && n.args.size() == 2)) {
      ir::ValueId idx = n.args.back();
      if (IsConst(idx)) {
        int e = n.param2 + int(out_.insts[idx].f[0]);
        n.param2 = std::clamp(e, 0, f_.vars[size_t(n.param)].elements - 1);
        n.args.erase(n.args.end() - 1);
      }
      return kNone;
    }
    if (ir::HasValue(n.op) && !n.args.empty()) {
      if (auto v = ir::Evaluate(out_, n, &eval_)) {
        n.op = ir::Op::Const;
        n.f = *v;
        n.args.clear();
      }
    }
    return kNone;
  }

  ir::Function& f_;
  const PassContext& ctx_;
  ir::BlockMap bm_;
  ir::EvalTarget eval_;
  ir::Function out_;
  std::vector<ir::ValueId> map_;    // old value -> new value (the current copy's, inside a body)
  std::vector<ir::ValueId> index_;  // per old loop being unrolled: the current copy's counter constant
  std::vector<int> loopMap_;        // per old loop kept: its LoopInfo in the current copy
  std::vector<ir::LoopInfo> loops_;
  std::vector<int> loopDepth_;   // per old loop being unrolled: keptDepth_ where its copies start
  // A block of the output: a copy of a loop body being unrolled, an If copied as an If, a kept Loop's body.
  struct Level {
    int loop = -1;         // the innermost loop being unrolled whose copy holds the block, or -1
    int guards = 0;        // guards opened in the block (closed at its end)
    bool pending = false;  // an exit happened: open a guard before the next instruction
    bool exited = false;   // a run-time exit in the block (or the then-block: exitedThen)
    bool exitedThen = false;
  };
  std::vector<Level> levels_{Level{}};
  std::vector<int> exitVar_;      // per old loop being unrolled: its exit flag variable, or -1
  std::vector<int> guardVar_;     // per old loop being unrolled: the body's own flag its guards test (MonotoneExit)
  std::vector<bool> exitMaybe_;   // per old loop being unrolled: a run-time exit in an earlier copy
  int unrolling_ = 0;             // loops being unrolled around the current point
  // per variable element, the value it holds in the output since the last marker that ends a block (a Store's
  // value or a Load's), or kNone: the copies' Loads of what an earlier copy stored fold (a loop-carried counter)
  std::vector<std::vector<ir::ValueId>> known_;
  bool tooLarge_ = false;         // the copies passed kMaxInsts (X3511)
  int keptDepth_ = 0;            // Ifs copied as Ifs (not folded) open at this point of the copy
  bool changed_ = false;
};

// The copies Load at their top what the previous copy Stored at its end. Where the copies end up in a block that
// also holds flow control, promote (straight-line code only) leaves them, so here, inside each run of
// instructions without a marker: a constant-element Load after a Store of that element reads the stored value, a
// Store overwritten before any Load of its variable goes, and so does a Store outside every loop that no later Load
// of its variable can read.
void ForwardInSegments(ir::Function& f) {
  Forwarder fwd(f.insts.size());
  std::vector<std::vector<ir::ValueId>> cur(f.vars.size());  // per var, element: value stored in this run, or kNone
  std::vector<std::vector<int>> pending(f.vars.size());      // the Store of it not read yet in this run, or -1
  auto reset = [&] {
    for (size_t v = 0; v < f.vars.size(); ++v) {
      cur[v].assign(size_t(std::max(1, f.vars[v].elements)), kNone);
      pending[v].assign(size_t(std::max(1, f.vars[v].elements)), -1);
    }
  };
  auto read = [&](size_t v) { std::fill(pending[v].begin(), pending[v].end(), -1); };
  reset();
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    fwd.Resolve(in);
    if (ir::IsMarker(in.op)) {
      reset();
      continue;
    }
    if (in.op == ir::Op::Load) {
      size_t v = size_t(in.param);
      if (in.args.empty() && cur[v][size_t(in.param2)] != kNone) {
        fwd.Replace(ir::ValueId(i), cur[v][size_t(in.param2)]);
        in.dead = true;
      } else {
        read(v);
      }
    } else if (in.op == ir::Op::Store) {
      size_t v = size_t(in.param);
      if (in.args.size() == 1) {
        size_t e = size_t(in.param2);
        if (pending[v][e] >= 0) f.insts[size_t(pending[v][e])].dead = true;  // overwritten unread
        cur[v][e] = in.args[0];
        pending[v][e] = int(i);
      } else {  // a run-time index: any element may change
        std::fill(cur[v].begin(), cur[v].end(), kNone);
        read(v);
      }
    }
  }
  fwd.Finish(f);
  // a Store outside every loop after the last Load of its variable is never read
  std::vector<long> lastLoad(f.vars.size(), -1);
  for (size_t i = 0; i < f.insts.size(); ++i)
    if (!f.insts[i].dead && f.insts[i].op == ir::Op::Load) lastLoad[size_t(f.insts[i].param)] = long(i);
  int loops = 0;
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    if (in.op == ir::Op::Loop) ++loops;
    if (in.op == ir::Op::EndLoop) --loops;
    if (in.op == ir::Op::Store && loops == 0 && long(i) > lastLoad[size_t(in.param)]) in.dead = true;
  }
}

}  // namespace

bool Unroll(ir::Function& f, const PassContext& ctx) {
  bool any = false;
  for (const ir::Inst& in : f.insts)
    if (!in.dead && in.op == ir::Op::Loop) {
      const ir::LoopInfo& l = f.loops[size_t(in.param)];
      any = any || ((l.hint == ir::FlowHint::Unroll || !ctx.target.keepFlowControl) && l.tripUniform < 0 && !l.boundOnly);
    }
  if (!any) return false;
  Unroller u(f, ctx);
  u.Copy(0, f.insts.size());
  if (!u.Changed()) return false;
  u.Finish();
  ForwardInSegments(f);
  // The forwarded values are the composes the front end stores (a float4 with one component written: its other
  // components swizzled from the Load); the front end's own unrolling kept components apart. Its folds run here
  // too, so /Od, which runs neither, gets the code the front end's unrolling gave it.
  ir::Compact(f);
  SwizzleFold(f, ctx);
  ir::Compact(f);
  CopyProp(f, ctx);
  return true;
}

}  // namespace hlslc::opt

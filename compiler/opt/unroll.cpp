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
// ends the copies there. A loop that cannot be unrolled is left as it is: a run-time trip count (an int uniform),
// a bound-only loop, a Break of its own under a run-time condition, and a count above 1024, which is X3511
// (fxc's limit, as the front end's).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

constexpr int kMaxUnroll = 1024;
constexpr ir::ValueId kNone = ~ir::ValueId(0);

class Unroller {
 public:
  Unroller(ir::Function& f, const PassContext& ctx) : f_(f), ctx_(ctx), bm_(ir::MapBlocks(f)) {
    eval_ = EvalTargetOf(ctx);
    map_.assign(f.insts.size(), kNone);
    index_.assign(f.loops.size(), kNone);
    loopMap_.assign(f.loops.size(), -1);
    loopDepth_.assign(f.loops.size(), 0);
    noUnroll_.assign(f.loops.size(), false);
    out_.insts.reserve(f.insts.size() * 2);
  }

  // Whether the Loop marker at `i` is unrolled here (reports X3511 for a count past the limit).
  bool Wanted(size_t i) {
    const ir::LoopInfo& l = f_.loops[size_t(f_.insts[i].param)];
    if (!(l.hint == ir::FlowHint::Unroll || !ctx_.target.keepFlowControl)) return false;
    if (l.tripUniform >= 0 || l.boundOnly || noUnroll_[size_t(f_.insts[i].param)]) return false;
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
  // condition), so its copies end here. Bail: a Break of that loop under a run-time condition: it is not unrolled.
  enum class Result { Done, Broke, Bail };
  Result Copy(size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead) continue;
      if (in.op == ir::Op::Loop && Wanted(i)) {
        const ir::LoopInfo& l = f_.loops[size_t(in.param)];
        size_t end = size_t(bm_.match[i]);
        size_t mark = out_.insts.size(), loopsMark = loops_.size();
        int depth = keptDepth_;
        Result r = Result::Done;
        for (int k = 0; k < l.trip && r == Result::Done; ++k) {
          ir::Inst c;
          c.op = ir::Op::Const;
          c.width = 1;
          c.kind = ir::ValueKind::Int;
          c.f = {float(l.start + k * l.step), 0, 0, 0};
          c.loc = l.loc;
          index_[size_t(in.param)] = Emit(std::move(c));
          loopDepth_[size_t(in.param)] = depth;
          r = Copy(i + 1, end);
        }
        index_[size_t(in.param)] = kNone;
        if (r != Result::Bail) {
          i = end;
          changed_ = true;
          continue;
        }
        // copied as a loop after all (the copies made so far go)
        out_.insts.resize(mark);
        loops_.resize(loopsMark);
        keptDepth_ = depth;
        noUnroll_[size_t(in.param)] = true;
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
        ++keptDepth_;
      }
      if (in.op == ir::Op::EndIf) --keptDepth_;
      if (in.op == ir::Op::Break || in.op == ir::Op::BreakIf) {
        int p = bm_.parent[i];
        while (p >= 0 && f_.insts[size_t(p)].op != ir::Op::Loop) p = bm_.parent[size_t(p)];
        size_t loop = size_t(f_.insts[size_t(p)].param);
        if (index_[loop] != kNone) {  // a break of a loop being unrolled
          if (in.op == ir::Op::BreakIf && out_.insts[map_[in.args[0]]].op == ir::Op::Const &&
              out_.insts[map_[in.args[0]]].f[0] == 0)
            continue;  // breakif 0
          bool always = in.op == ir::Op::Break || out_.insts[map_[in.args[0]]].op == ir::Op::Const;
          return always && keptDepth_ == loopDepth_[loop] ? Result::Broke : Result::Bail;
        }
      }
      ir::Inst n = in;
      for (ir::ValueId& a : n.args) a = map_[a];
      if (n.op == ir::Op::Loop) {  // a loop kept inside a copied body: its own LoopInfo per copy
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
      ir::ValueId folded = Fold(n);
      if (folded != kNone) {
        map_[i] = folded;
        continue;
      }
      map_[i] = Emit(std::move(n));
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
  std::vector<bool> noUnroll_;   // loops found to break at run time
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

// Lowering, part 5: which ifs and loops stay D3D9 flow control (docs/flow-control.md has the rules and their
// sources). The profile says what it can run (EntryRequest::keepFlowControl, dynamicFlow); the attributes and the
// policy (/Gfa, fxc's default, /Gfp: EntryRequest::flowPolicy) say what is wanted. A loop that cannot be unrolled
// (X3511) is found by trying: LowerEntry lowers again with that loop kept, so the choice is made per loop, here,
// and everything else in the shader stays as it was decided.
#include <fmt/format.h>

#include <algorithm>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

namespace {

bool Contains(const std::vector<const ast::Stmt*>& v, const ast::Stmt* s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

bool Lowerer::KeepIf(const ast::Stmt& s, const Val& cond) {
  if (s.attr == "flatten") return false;
  // what the profile can branch on: any condition with dynamic flow control (if_comp, or setp/predication),
  // only a bool uniform with static flow control (if b#), nothing without flow control
  bool can = req_.keepFlowControl && (req_.dynamicFlow || IsBoolUniform(cond));
  if (s.attr == "branch") {
    if (!can)
      diags_.Warning(s.attrLoc.Valid() ? s.attrLoc : s.loc, 3554,
                     fmt::format("unknown attribute branch, or attribute invalid for this statement: {} cannot "
                                 "branch on this condition ({}); the if is flattened",
                                 req_.profile,
                                 req_.keepFlowControl ? "static flow control branches on bool uniforms only"
                                                      : "no flow control"));
    return can;
  }
  switch (req_.flowPolicy) {
    case FlowPolicy::Prefer: return can;
    // fxc keeps `if (b)` on a bool uniform as `if b#` at ps_3_0 (Wine's effect preshader blob) but flattens it at
    // vs_2_0 (the BasicHLSL listing: the bools in c#, the if as mul/mad); every other if without [branch] is
    // flattened
    case FlowPolicy::Default: return can && req_.shaderMajor >= 3 && IsBoolUniform(cond);
    case FlowPolicy::Avoid: return false;
  }
  return false;
}

bool Lowerer::KeepLoop(const ast::Stmt& s) {
  if (s.attr == "unroll") return false;
  // a count from an int uniform cannot be unrolled (and unrolling it would index past the arrays it walks): kept
  // at once where the profile can run it, as fxc's `rep i0` for `i < g_iVect.x` at ps_3_0
  // (not in a pixel shader: its uniform arrays cannot be indexed at run time (X4511), so the loop unrolls to the
  // arrays' size (Loop: an out-of-bounds iteration after a run-time exit ends it), and one without arrays is kept
  // by the X3511 retry)
  bool asked = s.attr == "loop" || req_.flowPolicy == FlowPolicy::Prefer || Contains(keptLoops_, &s) ||
               (UniformTripCount(s) && req_.stage != isa::ShaderType::Pixel);
  if (!asked) return false;
  bool can = req_.keepFlowControl && WantsStructuredLoop(s);
  // a [loop] is never unrolled: fxc's X3531 where it would have to be (no loop instructions in the profile, or
  // static flow control only and the loop needs break_comp)
  if (!can && s.attr == "loop")
    diags_.Error(s.loc, 3531,
                 fmt::format("can't unroll loops marked with loop attribute ({} {})", req_.profile,
                             req_.keepFlowControl ? "has static flow control only: rep/loop with a constant or int "
                                                    "uniform count and no break, continue or return"
                                                  : "has no loop instructions"));
  return can;
}

bool Lowerer::StructuredGuards() const {
  // the "no exit yet" guards after a break, continue or return are flattened except under /Gfp
  return req_.keepFlowControl && req_.dynamicFlow && req_.flowPolicy == FlowPolicy::Prefer;
}

void Lowerer::UnrollFailed(const ast::Stmt& s) {
  if (s.attr == "unroll" || !req_.keepFlowControl || Contains(unrollFailed_, &s) || Contains(keptLoops_, &s)) return;
  if (WantsStructuredLoop(s)) unrollFailed_.push_back(&s);
}

// fxc unrolls what it can; a loop it cannot unroll stays a loop where the profile can run it. Each run that fails
// only with X3511 on loops the profile can keep is done again with those loops kept (its diagnostics dropped); the
// loops are statements of the syntax tree, so every inlined copy of one is kept. Ends: each retry keeps at least
// one more statement.
std::optional<ir::Function> LowerEntry(const ast::TranslationUnit& unit, const EntryRequest& request,
                                       DiagEngine& diags) {
  std::vector<const ast::Stmt*> kept, oldUnroll;
  EntryRequest req = request;
  for (;;) {
    DiagEngine trial = diags.Fork();
    Lowerer l(unit, req, trial);
    l.KeepLoops(kept);
    l.OldUnroll(oldUnroll);
    std::optional<ir::Function> fn = l.Run();
    // EntryRequest::unrollPass (unroll_loop.cpp): a loop left to opt::Unroll whose lowering took a decision sema's
    // unrolling may take otherwise goes back to sema's unrolling; after an error, every loop does (so the
    // diagnostics are sema's own). Ends: each retry adds a loop or turns the pass off.
    if (req.unrollPass && l.UsedUnrollPass() && trial.HasErrors()) {
      req.unrollPass = false;
      continue;
    }
    if (req.unrollPass && !l.UnrollRejected().empty()) {
      oldUnroll.insert(oldUnroll.end(), l.UnrollRejected().begin(), l.UnrollRejected().end());
      continue;
    }
    bool retry = trial.HasErrors() && !l.UnrollFailures().empty();
    for (const Diagnostic& d : trial.All())
      if (d.severity == Severity::Error && d.code != 3511 && d.code != 3512) retry = false;  // X3512: a sampler
                                                                      // assigned in the loop, reported either way
    if (!retry) {
      diags.Absorb(trial);
      return fn;
    }
    kept.insert(kept.end(), l.UnrollFailures().begin(), l.UnrollFailures().end());
  }
}

}  // namespace hlslc::sema

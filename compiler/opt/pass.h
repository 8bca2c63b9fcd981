// IR passes. Each pass is a free function in its own file that returns true when it changed the function.
// pipeline.cpp runs them in order and verifies the IR after every pass.
#pragma once
#include <algorithm>
#include <vector>

#include "compiler/ir/ir.h"
#include "profiles/profiles.h"

namespace hlslc::opt {

// What this target's code generation consumes, per profile (TargetFor, compiler/opt/target.cpp).
//
// keepFlowControl: the profile has flow control (Profile::flow > 0 and kCodegenFlowControl in target.cpp), so
// the IR may hold If/Else/EndIf, Loop/EndLoop, Break/BreakIf, LoopIndex and constant-element Load/Store (ir.h
// "Structure"). Which ifs and loops the front end keeps is its choice per statement (sema/flow_choice.cpp,
// docs/flow-control.md: [branch]/[loop], loops that cannot be unrolled, the /Gfa / default / /Gfp policy); the
// rest is flattened and unrolled, and without keepFlowControl the IR is straight-line.
struct Target {
  bool keepFlowControl = false;
  bool dynamicFlow = false;   // Profile::flow >= 2: if/break on computed conditions (if_comp, break_comp)
  bool predication = false;   // setp / (p0)
  int staticDepth = 0, dynamicDepth = 0;  // nesting limits from the profile data
};
Target TargetFor(const profiles::Profile& profile);

struct PassContext {
  const profiles::Profile& profile;
  isa::Version version;
  Target target = {};
  // Where a pass reports a located diagnostic (opt::Unroll: X3511); the driver fails the compile when the pipeline
  // added an error. Null (unit tests): the pass leaves the construct as it is.
  DiagEngine* diags = nullptr;
  // EvalTargetOf's answer, filled once by RunPipeline (constant folding asks for it in every run; it looks five
  // opcodes up in the ISA table). Unset: EvalTargetOf computes it.
  bool evalSet = false;
  ir::EvalTarget eval = {};
};

bool Unroll(ir::Function& f, const PassContext& ctx);       // Loop (hint Unroll, or any without flow control) -> copies
bool ConstFold(ir::Function& f, const PassContext& ctx);    // constants and algebraic identities
bool CopyProp(ir::Function& f, const PassContext& ctx);     // forward trivial copies (identity swizzles, 1-part composes)
bool SwizzleFold(ir::Function& f, const PassContext& ctx);  // swizzle-of-swizzle, swizzle-of-compose, compose-of-swizzles
bool Cse(ir::Function& f, const PassContext& ctx);          // common subexpressions
bool Dce(ir::Function& f, const PassContext& ctx);          // dead code
bool StoreElim(ir::Function& f, const PassContext& ctx);    // stores after a break, of the value already held, never read
bool MadFusion(ir::Function& f, const PassContext& ctx);    // a * b + c -> mad
bool PowExpand(ir::Function& f, const PassContext& ctx);    // pow(x, small integer) -> multiplications
bool Legalize(ir::Function& f, const PassContext& ctx);     // expand what the profile lacks (lrp, slt, nrm, ...)
bool IndexFold(ir::Function& f, const PassContext& ctx);    // c[a0.x + n] of index x + k -> c[a0.x + n + k]
bool SelectFold(ir::Function& f, const PassContext& ctx);   // lrp(cmp(d, 0, 1), a, b) -> cmp(d, b, a) (ps_2_0+)
bool Promote(ir::Function& f, const PassContext& ctx);      // mem2reg of code without control flow (Load/Store -> values)
// Ifs that do not stay flow control (FlowHint::Flatten; every If without keepFlowControl) -> straight-line selects
bool Flatten(ir::Function& f, const PassContext& ctx);

// Use replacement in O(1): a pass that walks the list forwards records "value `from` is now `to`" and calls
// Resolve(inst) on each instruction before it looks at it (SSA: every use of a value comes after it, so the
// uses are rewritten when the walk reaches them); Finish() rewrites whatever the walk did not visit (values
// appended at the end). Replacing every use eagerly would scan the whole list per replacement (quadratic).
class Forwarder {
 public:
  explicit Forwarder(size_t n) : to_(n) {
    for (size_t i = 0; i < n; ++i) to_[i] = ir::ValueId(i);
  }
  void Replace(ir::ValueId from, ir::ValueId to) {
    Grow(std::max(from, to));
    to_[from] = Find(to);
    any_ = true;
  }
  ir::ValueId Find(ir::ValueId v) {
    if (v >= to_.size()) return v;
    ir::ValueId root = v;
    while (to_[root] != root) root = to_[root];
    while (to_[v] != root) {  // path compression
      ir::ValueId next = to_[v];
      to_[v] = root;
      v = next;
    }
    return root;
  }
  void Resolve(ir::Inst& in) {
    if (!any_) return;
    for (ir::ValueId& a : in.args) a = Find(a);
  }
  void Finish(ir::Function& f) {
    if (!any_) return;
    for (ir::Inst& in : f.insts)
      if (!in.dead) Resolve(in);
  }

 private:
  void Grow(ir::ValueId v) {
    for (size_t i = to_.size(); i <= v; ++i) to_.push_back(ir::ValueId(i));
  }
  std::vector<ir::ValueId> to_;
  bool any_ = false;
};

// Appends an instruction and returns its id. New instructions go at the end of the list; passes that insert
// call ir::Compact-based reordering through Reorder() below.
ir::ValueId Append(ir::Function& f, ir::Inst inst);
// Appends `op(args)` of the given width at `loc`.
ir::ValueId AppendOp(ir::Function& f, ir::Op op, int width, ir::ArgList args, const SourceLoc& loc);
// Restores definition-before-use order after Append (a stable topological sort).
void Reorder(ir::Function& f);
// True when `v` is a constant whose every component is exactly `value`, sign of zero included.
bool IsSplat(const ir::Function& f, ir::ValueId v, float value);

// How this target computes the profile-dependent operations (what legalize and pow-expand will emit), for
// ir::Evaluate: folded constants are the bits the emitted code computes.
ir::EvalTarget EvalTargetOf(const PassContext& ctx);

bool RunPipeline(ir::Function& f, const PassContext& ctx, int optLevel, std::string* trace, std::string& error);

}  // namespace hlslc::opt

// IR passes. Each pass is a free function in its own file that returns true when it changed the function.
// pipeline.cpp runs them in order and verifies the IR after every pass.
#pragma once
#include "compiler/ir/ir.h"
#include "profiles/profiles.h"

namespace hlslc::opt {

struct PassContext {
  const profiles::Profile& profile;
  isa::Version version;
};

bool ConstFold(ir::Function& f, const PassContext& ctx);    // constants and algebraic identities
bool CopyProp(ir::Function& f, const PassContext& ctx);     // forward trivial copies (identity swizzles, 1-part composes)
bool SwizzleFold(ir::Function& f, const PassContext& ctx);  // swizzle-of-swizzle, swizzle-of-compose, compose-of-swizzles
bool Cse(ir::Function& f, const PassContext& ctx);          // common subexpressions
bool Dce(ir::Function& f, const PassContext& ctx);          // dead code
bool MadFusion(ir::Function& f, const PassContext& ctx);    // a * b + c -> mad
bool PowExpand(ir::Function& f, const PassContext& ctx);    // pow(x, small integer) -> multiplications
bool Legalize(ir::Function& f, const PassContext& ctx);     // expand what the profile lacks (lrp, slt, nrm, ...)

// Replaces every use of `from` by `to` (same width), returns the number of uses replaced.
inline int ReplaceUses(ir::Function& f, ir::ValueId from, ir::ValueId to) {
  int n = 0;
  for (ir::Inst& in : f.insts)
    if (!in.dead)
      for (ir::ValueId& a : in.args)
        if (a == from) {
          a = to;
          ++n;
        }
  return n;
}

// Appends an instruction and returns its id. New instructions go at the end of the list; passes that insert
// call ir::Compact-based reordering through Reorder() below.
ir::ValueId Append(ir::Function& f, ir::Inst inst);
// Appends `op(args)` of the given width at `loc`.
ir::ValueId AppendOp(ir::Function& f, ir::Op op, int width, std::vector<ir::ValueId> args, const SourceLoc& loc);
// Restores definition-before-use order after Append (a stable topological sort).
void Reorder(ir::Function& f);

bool RunPipeline(ir::Function& f, const PassContext& ctx, int optLevel, std::string* trace, std::string& error);

}  // namespace hlslc::opt

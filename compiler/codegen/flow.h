// Flow-control planning (flow.cpp), internal to code generation: decided once over the structured IR before
// instruction selection, so register binding (i#, b#) and selection agree (docs/architecture.md "Flow control and
// relative addressing").
#pragma once
#include <cstdint>
#include <vector>

#include "compiler/ir/ir.h"
#include "profiles/profiles.h"

namespace hlslc::codegen {

enum class IfKind : uint8_t {
  Static,      // if b# (the condition is a bool uniform read only as conditions)
  Dynamic,     // if_comp (if_ne c, -c, or the comparison the condition computes)
  Predicated,  // setp_comp p0 and (p0) / (!p0) on every instruction of the branches
};

struct FlowPlan {
  bool any = false;                 // the function has flow-control markers
  std::vector<IfKind> ifKind;       // per instruction (If markers)
  std::vector<int> ifBool;          // per instruction: the bool uniform of an if b#, else -1
  std::vector<int> loopOf;          // per instruction: the innermost Loop marker enclosing it, -1 = none
  std::vector<int> blockOf;         // per instruction: the innermost If or Loop marker enclosing it, -1 = root
  std::vector<int> outerOf;         // per instruction: the outermost marker enclosing it, -1 = root
  std::vector<bool> loopAL;         // per LoopInfo: loop aL, i# (else rep i#)
  std::vector<bool> loopShadow;     // per LoopInfo: a temporary counts the LoopIndex (read as a value or via a0)
  std::vector<bool> indexAL;        // per instruction: a UniformIndexed read as c[aL + n] (else c[a0.x + n])
  std::vector<int> hoistTo;         // per instruction: a texture read emitted just before this marker, -1 in place
  std::vector<bool> intUniform;     // per uniform: bound in i# (a loop's trip count)
  std::vector<bool> boolUniform;    // per uniform: bound in b# (if b#)
};

// Plans `f` for `p`; reports what the profile cannot branch on, X4511 (indexing in pixel shaders), X4121 / X4014
// (gradient texture reads that cannot leave divergent flow control; a hoisted one is warning X4121).
bool PlanFlow(const ir::Function& f, const profiles::Profile& p, DiagEngine& diags, FlowPlan& plan);

// The comparison an if/break can test directly: `cond` computed as slt(a, b) / sge(a, b) with its operands.
struct Comparison {
  uint8_t control = 5;  // 1 gt, 2 eq, 3 ge, 4 lt, 5 ne, 6 le (isa if_comp encoding)
  ir::ValueId a = 0, b = 0;
  bool againstNeg = true;  // ne against -cond: if_ne c, -c (true exactly when c != 0)
};
Comparison ConditionOf(const ir::Function& f, ir::ValueId cond);

}  // namespace hlslc::codegen

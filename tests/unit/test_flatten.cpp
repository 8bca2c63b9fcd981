// opt::Flatten on hand-built structured IR: every case runs the structured IR and the flattened IR in the reference
// interpreter (ir_interp.h) and compares both with values worked out by hand; the flattened IR has no If left
// (where the If is to be flattened), and the merges are the selects the front end's journal merge made.
#include <catch2/catch.hpp>

#include "compiler/opt/pass.h"
#include "ir_builder.h"
#include "ir_interp.h"

using namespace hlslc;
using test::Append;
using interp::Interp;
using interp::V4;

namespace {

ir::Function Shader(int inputs) {
  ir::Function f;
  f.stage = isa::ShaderType::Pixel;
  for (int i = 0; i < inputs; ++i) f.inputs.push_back({"TEXCOORD", i, 4, {}, false, false, false});
  f.outputs.push_back({"COLOR", 0, 4, {}, false, false, false});
  return f;
}

int Var(ir::Function& f, const char* name, int width = 4, bool partial = false) {
  ir::VarInfo v;
  v.name = name;
  v.width = uint8_t(width);
  v.partial = partial;
  f.vars.push_back(v);
  return int(f.vars.size() - 1);
}

ir::ValueId Const(ir::Function& f, V4 v, int width) {
  ir::ValueId id = Append(f, ir::Op::Const, width);
  f.insts[id].f = v;
  return id;
}

ir::ValueId Swz(ir::Function& f, ir::ValueId a, std::vector<uint8_t> comps) {
  ir::ValueId id = Append(f, ir::Op::Swizzle, int(comps.size()), {a});
  for (size_t k = 0; k < comps.size(); ++k) f.insts[id].swz[k] = comps[k];
  return id;
}

// 0 < in.x as a 0/1 condition
ir::ValueId Positive(ir::Function& f, ir::ValueId in, uint8_t comp) {
  return Append(f, ir::Op::Slt, 1, {Const(f, {0, 0, 0, 0}, 1), Swz(f, in, {comp})});
}

std::string Check(const ir::Function& f) {
  std::string e;
  return ir::Verify(f, e) ? std::string("ok") : e;
}

int Count(const ir::Function& f, ir::Op op) {
  int n = 0;
  for (const ir::Inst& in : f.insts) n += in.op == op && !in.dead;
  return n;
}

struct Result {
  V4 color;
  bool killed;
};

Result Run(const ir::Function& f, std::vector<V4> inputs) {
  Interp it{f, std::move(inputs), {}};
  it.Run();
  return {it.outputs[0], it.killed};
}

// Flattens a copy of `f` for `profile` (keepFlowControl as the profile has it); checks it verifies.
ir::Function Flattened(const ir::Function& f, const char* profile = "ps_2_0") {
  ir::Function g = f;
  const profiles::Profile& p = *profiles::FindProfile(profile);
  opt::PassContext ctx{p, p.Version(), opt::TargetFor(p)};
  INFO(ir::Print(g));
  REQUIRE(Check(g) == "ok");
  opt::Flatten(g, ctx);
  ir::Compact(g);
  INFO(ir::Print(g));
  REQUIRE(Check(g) == "ok");
  return g;
}

void Same(const ir::Function& f, const ir::Function& g, const std::vector<V4>& inputs, V4 expect,
          bool killed = false) {
  Result a = Run(f, inputs), b = Run(g, inputs);
  INFO(ir::Print(g));
  CHECK(a.color == expect);
  CHECK(b.color == expect);
  CHECK(a.killed == killed);
  CHECK(b.killed == killed);
}

}  // namespace

TEST_CASE("flatten: if/else on a variable becomes one 4-wide select") {
  ir::Function f = Shader(2);
  int r = Var(f, "r");
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0), in1 = Append(f, ir::Op::Input, 4, {}, 1);
  ir::ValueId c = Positive(f, in0, 0);
  Append(f, ir::Op::Store, 4, {Const(f, {1, 2, 3, 4}, 4)}, r);
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
  Append(f, ir::Op::Store, 4, {in1}, r);
  Append(f, ir::Op::Else, 1);
  ir::ValueId l = Append(f, ir::Op::Load, 4, {}, r);
  Append(f, ir::Op::Store, 4, {Append(f, ir::Op::Add, 4, {l, l})}, r);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::Output, 4, {Append(f, ir::Op::Load, 4, {}, r)}, 0);
  ir::Function g = Flattened(f);
  CHECK(Count(g, ir::Op::If) == 0);
  CHECK(Count(g, ir::Op::Lrp) == 1);
  Same(f, g, {{1, 0, 0, 0}, {5, 6, 7, 8}}, {5, 6, 7, 8});
  Same(f, g, {{-1, 0, 0, 0}, {5, 6, 7, 8}}, {2, 4, 6, 8});
  Same(f, g, {{0, 0, 0, 0}, {5, 6, 7, 8}}, {2, 4, 6, 8});
}

TEST_CASE("flatten: a partial-component write merges only the components written") {
  // r = in1; if (in0.x > 0) r.y = in0.y; -> one scalar lrp, the other three components untouched
  ir::Function f = Shader(2);
  int r = Var(f, "r");
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0), in1 = Append(f, ir::Op::Input, 4, {}, 1);
  ir::ValueId c = Positive(f, in0, 0);
  Append(f, ir::Op::Store, 4, {in1}, r);
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
  ir::ValueId v = Append(f, ir::Op::Compose, 4, {Swz(f, in1, {0}), Swz(f, in0, {1}), Swz(f, in1, {2, 3})});
  Append(f, ir::Op::Store, 4, {v}, r);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::Output, 4, {Append(f, ir::Op::Load, 4, {}, r)}, 0);
  ir::Function g = Flattened(f);
  CHECK(Count(g, ir::Op::If) == 0);
  REQUIRE(Count(g, ir::Op::Lrp) == 1);
  for (const ir::Inst& in : g.insts)
    if (in.op == ir::Op::Lrp) CHECK(in.width == 1);
  Same(f, g, {{2, 9, 0, 0}, {1, 2, 3, 4}}, {1, 9, 3, 4});
  Same(f, g, {{-2, 9, 0, 0}, {1, 2, 3, 4}}, {1, 2, 3, 4});
}

TEST_CASE("flatten: nested ifs, an accumulation is a mad, half stays partial") {
  // half4 r = in1; if (in0.x > 0) { r += in0; if (in0.y > 0) r = 7; else r.w = 0; }
  ir::Function f = Shader(2);
  int r = Var(f, "r", 4, true);
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0), in1 = Append(f, ir::Op::Input, 4, {}, 1);
  ir::ValueId c = Positive(f, in0, 0);
  Append(f, ir::Op::Store, 4, {in1}, r);
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
  ir::ValueId l = Append(f, ir::Op::Load, 4, {}, r);
  Append(f, ir::Op::Store, 4, {Append(f, ir::Op::Add, 4, {l, in0})}, r);
  ir::ValueId c2 = Positive(f, in0, 1);
  Append(f, ir::Op::If, 1, {c2}, int(ir::FlowHint::Flatten));
  Append(f, ir::Op::Store, 4, {Const(f, {7, 7, 7, 7}, 4)}, r);
  Append(f, ir::Op::Else, 1);
  ir::ValueId l2 = Append(f, ir::Op::Load, 4, {}, r);
  Append(f, ir::Op::Store, 4, {Append(f, ir::Op::Compose, 4, {Swz(f, l2, {0, 1, 2}), Const(f, {0}, 1)})}, r);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::Output, 4, {Append(f, ir::Op::Load, 4, {}, r)}, 0);
  ir::Function g = Flattened(f);
  CHECK(Count(g, ir::Op::If) == 0);
  int partial = 0, merges = 0;
  for (const ir::Inst& in : g.insts)
    if (in.op == ir::Op::Lrp || in.op == ir::Op::Mad) ++merges, partial += in.partial;
  CHECK(merges == partial);
  CHECK(merges >= 2);
  Same(f, g, {{1, 2, 3, 4}, {10, 20, 30, 40}}, {7, 7, 7, 7});
  Same(f, g, {{1, -2, 3, 4}, {10, 20, 30, 40}}, {11, 18, 33, 0});
  Same(f, g, {{-1, 2, 3, 4}, {10, 20, 30, 40}}, {10, 20, 30, 40});
}

TEST_CASE("flatten: discard and clip in flattened branches kill only where the branch runs") {
  // if (in0.x > 0) { if (in0.y > 0) discard; } else clip(in0.zzzz);
  ir::Function f = Shader(1);
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0);
  ir::ValueId c = Positive(f, in0, 0);
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
  ir::ValueId c2 = Positive(f, in0, 1);
  Append(f, ir::Op::If, 1, {c2}, int(ir::FlowHint::Flatten));
  Append(f, ir::Op::Kill, 1, {Const(f, {-1}, 1)});
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::Else, 1);
  Append(f, ir::Op::Kill, 4, {Swz(f, in0, {2, 2, 2, 2})});
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::Output, 4, {in0}, 0);
  ir::Function g = Flattened(f);
  CHECK(Count(g, ir::Op::If) == 0);
  CHECK(Count(g, ir::Op::Kill) == 2);
  Same(f, g, {{1, 1, -5, 0}}, {1, 1, -5, 0}, true);     // both ifs taken: discard
  Same(f, g, {{1, -1, -5, 0}}, {1, -1, -5, 0}, false);  // then-block without the discard; the clip is the else's
  Same(f, g, {{-1, 1, -5, 0}}, {-1, 1, -5, 0}, true);   // else: clip(-5)
  Same(f, g, {{-1, 1, 5, 0}}, {-1, 1, 5, 0}, false);    // else: clip(5)
}

TEST_CASE("flatten: exit flags in a loop body: break sets the flag with max, the guard keeps its branch value") {
  // acc = 0; for (i = 0..2) { if (i > in.x) break; acc += 1; } with the break as $brk and the rest guarded by
  // 1 - $brk, as the front end lowers an unrolled loop (two iterations written out)
  ir::Function f = Shader(1);
  int acc = Var(f, "acc", 1), brk = Var(f, "$brk", 1);
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0);
  ir::ValueId x = Swz(f, in0, {0});
  Append(f, ir::Op::Store, 1, {Const(f, {0}, 1)}, acc);
  Append(f, ir::Op::Store, 1, {Const(f, {0}, 1)}, brk);
  for (int it = 0; it < 2; ++it) {
    ir::ValueId lb = Append(f, ir::Op::Load, 1, {}, brk);
    ir::ValueId alive = Append(f, ir::Op::Add, 1, {Const(f, {1}, 1), Append(f, ir::Op::Neg, 1, {lb})});
    Append(f, ir::Op::If, 1, {alive}, int(ir::FlowHint::Flatten));
    ir::ValueId c = Append(f, ir::Op::Slt, 1, {x, Const(f, {float(it)}, 1)});
    Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
    Append(f, ir::Op::Store, 1, {Const(f, {1}, 1)}, brk);
    Append(f, ir::Op::EndIf, 1);
    ir::ValueId lb2 = Append(f, ir::Op::Load, 1, {}, brk);
    ir::ValueId alive2 = Append(f, ir::Op::Add, 1, {Const(f, {1}, 1), Append(f, ir::Op::Neg, 1, {lb2})});
    Append(f, ir::Op::If, 1, {alive2}, int(ir::FlowHint::Flatten));
    ir::ValueId la = Append(f, ir::Op::Load, 1, {}, acc);
    Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Add, 1, {la, Const(f, {1}, 1)})}, acc);
    Append(f, ir::Op::EndIf, 1);
    Append(f, ir::Op::EndIf, 1);
  }
  ir::ValueId out = Append(f, ir::Op::Compose, 4, {Append(f, ir::Op::Load, 1, {}, acc), Append(f, ir::Op::Load, 1, {}, brk), x, x});
  Append(f, ir::Op::Output, 4, {out}, 0);
  ir::Function g = Flattened(f);
  CHECK(Count(g, ir::Op::If) == 0);
  CHECK(Count(g, ir::Op::Max) >= 1);  // the flag set in a branch
  Same(f, g, {{3, 0, 0, 0}}, {2, 0, 3, 3});           // never breaks
  Same(f, g, {{0.5f, 0, 0, 0}}, {1, 1, 0.5f, 0.5f});  // breaks in the second iteration
  Same(f, g, {{-1, 0, 0, 0}}, {0, 1, -1, -1});        // breaks at once
}

TEST_CASE("flatten: a kept loop around a flattened if, a kept [branch] if stays") {
  // ps_3_0: acc = 0; loop 3 times { if (in.x > acc) [flatten] acc += 2; } then [branch] if (in.y > 0) acc = -acc
  ir::Function f = Shader(1);
  int acc = Var(f, "acc", 1);
  ir::LoopInfo li;
  li.trip = 3;
  f.loops.push_back(li);
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0);
  ir::ValueId x = Swz(f, in0, {0});
  Append(f, ir::Op::Store, 1, {Const(f, {0}, 1)}, acc);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId la = Append(f, ir::Op::Load, 1, {}, acc);
  ir::ValueId c = Append(f, ir::Op::Slt, 1, {la, x});
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
  ir::ValueId lb = Append(f, ir::Op::Load, 1, {}, acc);
  Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Add, 1, {lb, Const(f, {2}, 1)})}, acc);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::EndLoop, 1);
  ir::ValueId c2 = Positive(f, in0, 1);
  Append(f, ir::Op::If, 1, {c2}, int(ir::FlowHint::Branch));
  ir::ValueId lc = Append(f, ir::Op::Load, 1, {}, acc);
  Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Neg, 1, {lc})}, acc);
  Append(f, ir::Op::EndIf, 1);
  ir::ValueId ld = Append(f, ir::Op::Load, 1, {}, acc);
  Append(f, ir::Op::Output, 4, {Append(f, ir::Op::Compose, 4, {ld, ld, ld, ld})}, 0);
  ir::Function g = Flattened(f, "ps_3_0");
  CHECK(Count(g, ir::Op::If) == 1);  // the [branch]
  CHECK(Count(g, ir::Op::Loop) == 1);
  Same(f, g, {{3, -1, 0, 0}}, {4, 4, 4, 4});     // 0 < 3: 2; 2 < 3: 4; 4 < 3 no
  Same(f, g, {{1, 1, 0, 0}}, {-2, -2, -2, -2});  // 0 < 1: 2, then no; negated
  Same(f, g, {{-1, -1, 0, 0}}, {0, 0, 0, 0});
}

TEST_CASE("flatten: without flow control every If goes, a constant condition picks its block") {
  ir::Function f = Shader(1);
  int r = Var(f, "r");
  ir::ValueId in0 = Append(f, ir::Op::Input, 4, {}, 0);
  Append(f, ir::Op::Store, 4, {in0}, r);
  ir::ValueId c = Positive(f, in0, 0);
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Branch));
  Append(f, ir::Op::Store, 4, {Const(f, {1, 1, 1, 1}, 4)}, r);
  Append(f, ir::Op::EndIf, 1);
  ir::ValueId zero = Append(f, ir::Op::Add, 1, {Const(f, {1}, 1), Append(f, ir::Op::Neg, 1, {Const(f, {1}, 1)})});
  Append(f, ir::Op::If, 1, {zero}, int(ir::FlowHint::Flatten));
  Append(f, ir::Op::Store, 4, {Const(f, {9, 9, 9, 9}, 4)}, r);
  Append(f, ir::Op::Kill, 1, {Const(f, {-1}, 1)});
  Append(f, ir::Op::Else, 1);
  ir::ValueId l = Append(f, ir::Op::Load, 4, {}, r);
  Append(f, ir::Op::Store, 4, {Append(f, ir::Op::Add, 4, {l, l})}, r);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::Output, 4, {Append(f, ir::Op::Load, 4, {}, r)}, 0);
  ir::Function g = Flattened(f, "ps_2_0");
  CHECK(Count(g, ir::Op::If) == 0);
  CHECK(Count(g, ir::Op::Kill) == 0);  // the block under the constant 0 is gone
  Same(f, g, {{2, 3, 4, 5}}, {2, 2, 2, 2});
  Same(f, g, {{-2, 3, 4, 5}}, {-4, 6, 8, 10});
}

// Code generation of D3D9 flow control and relative addressing (compiler/codegen/flow.cpp, select.cpp,
// regalloc.cpp) from hand-built structured IR (compiler/ir/ir.h "Structure"), executed on the VM per lane.
// Expected values are computed here in C++ from the same inputs, independently of the compiler.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "compiler/codegen/codegen.h"
#include "compiler/driver/fit.h"
#include "ir_builder.h"
#include "vm/isa/assemble.h"
#include "profiles/check.h"
#include "vm/exec/machine.h"

using namespace hlslc;
using ir::Op;
using ir::ValueId;

namespace {

// A small IR builder: every helper appends one instruction.
struct Ir {
  ir::Function f;
  ValueId Add(Op op, int width, std::vector<ValueId> args = {}, int param = 0, int param2 = 0) {
    return test::Append(f, op, width, std::move(args), param, param2);
  }
  ValueId Const(std::array<float, 4> v, int width) {
    ValueId c = Add(Op::Const, width);
    f.insts[c].f = v;
    return c;
  }
  ValueId Swz(ValueId a, std::vector<uint8_t> comps) {
    ValueId s = Add(Op::Swizzle, int(comps.size()), {a});
    for (size_t k = 0; k < comps.size(); ++k) f.insts[s].swz[k] = comps[k];
    return s;
  }
  void Marker(Op op, std::vector<ValueId> args = {}, int param = 0) { Add(op, 1, std::move(args), param); }
  int Var(int width, int elements = 1) {
    ir::VarInfo v;
    v.width = uint8_t(width);
    v.elements = elements;
    f.vars.push_back(v);
    return int(f.vars.size() - 1);
  }
  int Loop(int trip, int tripUniform = -1, int start = 0, int step = 1) {
    ir::LoopInfo l;
    l.trip = trip;
    l.tripUniform = tripUniform;
    l.start = start;
    l.step = step;
    f.loops.push_back(l);
    return int(f.loops.size() - 1);
  }
  int Uniform(const std::string& name, ir::Uniform::Kind kind, int regs = 1, int elements = 1) {
    ir::Uniform u;
    u.name = name;
    u.kind = kind;
    u.regCount = regs;
    u.elements = elements;
    u.typeText = kind == ir::Uniform::Kind::Int ? "int" : kind == ir::Uniform::Kind::Bool ? "bool" : "float4";
    u.cls = kind == ir::Uniform::Kind::Float ? ir::Uniform::Class::Vector : ir::Uniform::Class::Scalar;
    u.loc.physLine = int(f.uniforms.size()) + 1;  // declaration order
    f.uniforms.push_back(u);
    return int(f.uniforms.size() - 1);
  }
  void Input(const std::string& sem, int index = 0) { f.inputs.push_back({sem, index, 4, {}}); }
  void Output(const std::string& sem, int index = 0) { f.outputs.push_back({sem, index, 4, {}}); }
};

struct Built {
  codegen::Output out;
  vm::Program prog;
  std::string diags;
};

Built Build(const Ir& ir, const std::string& profile) {
  std::string err;
  INFO(ir::Print(ir.f));
  REQUIRE(ir::Verify(ir.f, err));
  const profiles::Profile* p = profiles::FindProfile(profile);
  REQUIRE(p);
  SourceManager sm;
  DiagEngine diags(sm);
  auto sel = codegen::Select(ir.f, *p, diags);
  INFO(diags.FormatAll(DiagFormat::Fxc, false));
  REQUIRE(sel);
  codegen::AllocateRegisters(*sel);
  Built b;
  b.out = codegen::Emit(ir.f, *sel, *p, "");
  b.diags = diags.FormatAll(DiagFormat::Fxc, false);
  if (std::getenv("FLOWGEN_LISTINGS")) std::printf("==== %s\n%s%s\n", profile.c_str(), b.diags.c_str(), b.out.listing.c_str());
  INFO(b.out.listing);
  profiles::CheckResult check = profiles::Check(b.out.program, *p);
  for (const auto& v : check.violations) INFO(v.message);
  CHECK(check.Fits());
  auto prog = vm::Load(b.out.tokens, err);
  INFO(err);
  REQUIRE(prog);
  b.prog = *prog;
  return b;
}

// Runs with per-lane inputs v0/t0 = input(lane) and the given constants; returns output register 0 per lane.
std::vector<std::array<float, 4>> Run(const Built& b, vm::Constants k, std::function<std::array<float, 4>(int)> input) {
  for (auto& [r, v] : b.prog.defs) {
    if (k.f.size() <= size_t(r)) k.f.resize(size_t(r) + 1);
    k.f[size_t(r)] = v;
  }
  for (auto& [r, v] : b.prog.defis) {
    if (k.i.size() <= size_t(r)) k.i.resize(size_t(r) + 1);
    k.i[size_t(r)] = v;
  }
  vm::Machine m(b.prog);
  m.SetConstants(&k);
  bool pixel = b.prog.version.IsPixel();
  vm::File in = pixel && b.prog.version.major < 3 ? vm::File::Texture : vm::File::Input;
  for (int l = 0; l < vm::kLanes; ++l) {
    auto v = input(l);
    for (int c = 0; c < 4; ++c) m.Reg(in, 0)[size_t(c)][size_t(l)] = v[size_t(c)];
  }
  INFO(b.out.listing);
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  vm::File out = pixel ? vm::File::ColorOut : b.prog.version.major >= 3 ? vm::File::Output : vm::File::RastOut;
  std::vector<std::array<float, 4>> r(vm::kLanes);
  for (int l = 0; l < vm::kLanes; ++l)
    for (int c = 0; c < 4; ++c) r[size_t(l)][size_t(c)] = m.Reg(out, 0)[size_t(c)][size_t(l)];
  return r;
}

bool Has(const std::string& listing, const std::string& text) { return listing.find(text) != std::string::npos; }

}  // namespace

TEST_CASE("vs_2_0: loop aL, i# over an int uniform, the counter indexes a constant array through aL") {
  Ir b;
  int n = b.Uniform("Count", ir::Uniform::Kind::Int);
  int a = b.Uniform("Values", ir::Uniform::Kind::Float, 4, 4);
  b.Input("POSITION");
  b.Output("POSITION");
  int sum = b.Var(4);
  int loop = b.Loop(255, n);
  b.Add(Op::Store, 1, {b.Const({0, 0, 0, 0}, 4)}, sum);
  b.Marker(Op::Loop, {}, loop);
  ValueId i = b.Add(Op::LoopIndex, 1, {}, loop);
  ValueId e = b.Add(Op::UniformIndexed, 4, {i}, a);
  ValueId s = b.Add(Op::Load, 4, {}, sum);
  b.Add(Op::Store, 1, {b.Add(Op::Add, 4, {s, e})}, sum);
  b.Marker(Op::EndLoop);
  b.Add(Op::Output, 4, {b.Add(Op::Load, 4, {}, sum)}, 0);
  Built out = Build(b, "vs_2_0");
  INFO(out.out.listing);
  // the uniform's own i0: D3DX sets an int parameter's register to (n, 0, 1, 0), the start and step of loop aL
  CHECK(Has(out.out.listing, "loop aL, i0"));
  CHECK(Has(out.out.listing, "c0[aL]"));
  CHECK(!Has(out.out.listing, "mova"));
  std::vector<std::array<float, 4>> values{{1, 2, 3, 4}, {10, 20, 30, 40}, {100, 200, 300, 400}, {-1, -2, -3, -4}};
  for (int count : {0, 1, 3, 4}) {
    vm::Constants k;
    k.i = {{count, 0, 1, 0}};
    k.f.assign(4, {});
    for (int r = 0; r < 4; ++r) k.f[size_t(r)] = values[size_t(r)];  // Values in c0..c3 (Count is i0)
    auto r = Run(out, k, [](int) { return std::array<float, 4>{0, 0, 0, 1}; });
    std::array<float, 4> want{0, 0, 0, 0};
    for (int e2 = 0; e2 < count; ++e2)
      for (int c = 0; c < 4; ++c) want[size_t(c)] += values[size_t(e2)][size_t(c)];
    INFO("count " << count);
    for (int c = 0; c < 4; ++c) CHECK(r[0][size_t(c)] == want[size_t(c)]);
  }
}

TEST_CASE("vs_2_0: if b# on a bool uniform, else branch") {
  Ir b;
  int flag = b.Uniform("Flag", ir::Uniform::Kind::Bool);
  b.Input("POSITION");
  b.Output("POSITION");
  int r = b.Var(4);
  ValueId pos = b.Add(Op::Input, 4, {}, 0);
  ValueId cond = b.Swz(b.Add(Op::Uniform, 4, {}, flag), {0});
  b.Marker(Op::If, {cond});
  b.Add(Op::Store, 1, {b.Add(Op::Mul, 4, {pos, b.Const({2, 2, 2, 2}, 4)})}, r);
  b.Marker(Op::Else);
  b.Add(Op::Store, 1, {b.Add(Op::Add, 4, {pos, b.Const({1, 1, 1, 1}, 4)})}, r);
  b.Marker(Op::EndIf);
  b.Add(Op::Output, 4, {b.Add(Op::Load, 4, {}, r)}, 0);
  Built out = Build(b, "vs_2_0");
  CHECK(Has(out.out.listing, "if b0"));
  CHECK(Has(out.out.listing, "else"));
  for (bool on : {false, true}) {
    vm::Constants k;
    k.b = {on};
    auto res = Run(out, k, [](int l) { return std::array<float, 4>{float(l), -float(l), 0.5f, 1}; });
    for (int l = 0; l < vm::kLanes; ++l) {
      std::array<float, 4> in{float(l), -float(l), 0.5f, 1};
      for (int c = 0; c < 4; ++c) CHECK(res[size_t(l)][size_t(c)] == (on ? in[size_t(c)] * 2 : in[size_t(c)] + 1));
    }
  }
}

TEST_CASE("vs_2_a: if_comp on a per-vertex condition, a loop left by break_comp") {
  Ir b;
  b.Input("POSITION");
  b.Output("POSITION");
  int acc = b.Var(1);
  int loop = b.Loop(10);
  ValueId pos = b.Add(Op::Input, 4, {}, 0);
  ValueId x = b.Swz(pos, {0});
  b.Add(Op::Store, 1, {b.Const({0, 0, 0, 0}, 1)}, acc);
  // acc += 1 until acc >= x (at most 10 times)
  b.Marker(Op::Loop, {}, loop);
  ValueId a0 = b.Add(Op::Load, 1, {}, acc);
  b.Marker(Op::BreakIf, {b.Add(Op::Sge, 1, {a0, x})});
  ValueId a1 = b.Add(Op::Load, 1, {}, acc);
  b.Add(Op::Store, 1, {b.Add(Op::Add, 1, {a1, b.Const({1, 0, 0, 0}, 1)})}, acc);
  b.Marker(Op::EndLoop);
  int r = b.Var(4);
  ValueId y = b.Swz(pos, {1});
  b.Marker(Op::If, {b.Add(Op::Slt, 1, {y, b.Const({0, 0, 0, 0}, 1)})});
  b.Add(Op::Store, 1, {b.Add(Op::Neg, 4, {pos})}, r);
  b.Marker(Op::Else);
  b.Add(Op::Store, 1, {pos}, r);
  b.Marker(Op::EndIf);
  ValueId fin = b.Add(Op::Load, 4, {}, r);
  ValueId acc4 = b.Swz(b.Add(Op::Load, 1, {}, acc), {0, 0, 0, 0});
  b.Add(Op::Output, 4, {b.Add(Op::Add, 4, {fin, acc4})}, 0);
  Built out = Build(b, "vs_2_a");
  CHECK(Has(out.out.listing, "break_ge"));
  CHECK(Has(out.out.listing, "if_lt"));
  CHECK(Has(out.out.listing, "rep i0"));
  CHECK(Has(out.out.listing, "defi i0, 10, 0, 1, 0"));
  auto input = [](int l) { return std::array<float, 4>{float(l) - 3.5f, float(l % 3) - 1, 2, 1}; };
  auto res = Run(out, {}, input);
  for (int l = 0; l < vm::kLanes; ++l) {
    auto in = input(l);
    float a2 = 0;
    for (int k = 0; k < 10; ++k) {
      if (a2 >= in[0]) break;
      a2 += 1;
    }
    for (int c = 0; c < 4; ++c) {
      float base = in[1] < 0 ? -in[size_t(c)] : in[size_t(c)];
      INFO("lane " << l << " comp " << c);
      CHECK(res[size_t(l)][size_t(c)] == base + a2);
    }
  }
}

TEST_CASE("vs_1_1: relative addressing with mov a0.x, two different indices in one expression") {
  Ir b;
  int arr = b.Uniform("Table", ir::Uniform::Kind::Float, 8, 8);
  b.Input("POSITION");
  b.Output("POSITION");
  ValueId pos = b.Add(Op::Input, 4, {}, 0);
  ValueId i = b.Swz(pos, {0}), j = b.Swz(pos, {1});
  ValueId ti = b.Add(Op::UniformIndexed, 4, {i}, arr);
  ValueId tj = b.Add(Op::UniformIndexed, 4, {j}, arr, 1);  // Table[j + 1]
  b.Add(Op::Output, 4, {b.Add(Op::Add, 4, {ti, tj})}, 0);
  Built out = Build(b, "vs_1_1");
  CHECK(Has(out.out.listing, "mov a0.x"));
  CHECK(Has(out.out.listing, "c0[a0.x]"));
  CHECK(Has(out.out.listing, "c1[a0.x]"));
  vm::Constants k;
  for (int r = 0; r < 8; ++r) k.f.push_back({float(r), float(r * 10), float(-r), 0.5f * float(r)});
  auto input = [](int l) { return std::array<float, 4>{float(l % 8), float((l * 3) % 7), 0, 1}; };
  auto res = Run(out, k, input);
  for (int l = 0; l < vm::kLanes; ++l) {
    auto in = input(l);
    int ri = int(in[0]), rj = int(in[1]) + 1;
    for (int c = 0; c < 4; ++c) CHECK(res[size_t(l)][size_t(c)] == k.f[size_t(ri)][size_t(c)] + k.f[size_t(rj)][size_t(c)]);
  }
}

TEST_CASE("vs_3_0: loop aL, i# with a constant trip count; the counter reads c[aL + n]; liveness across the back edge") {
  Ir b;
  int arr = b.Uniform("Weights", ir::Uniform::Kind::Float, 6, 6);
  b.Input("POSITION");
  b.Output("POSITION");
  ValueId pos = b.Add(Op::Input, 4, {}, 0);
  ValueId scale = b.Add(Op::Mul, 4, {pos, b.Const({3, 3, 3, 3}, 4)});  // defined before, read inside the loop
  int sum = b.Var(4);
  int loop = b.Loop(4, -1, 1, 1);  // elements 1..4
  b.Add(Op::Store, 1, {b.Const({0, 0, 0, 0}, 4)}, sum);
  b.Marker(Op::Loop, {}, loop);
  ValueId i = b.Add(Op::LoopIndex, 1, {}, loop);
  ValueId w = b.Add(Op::UniformIndexed, 4, {i}, arr);
  ValueId t = b.Add(Op::Mul, 4, {w, scale});  // a temp local to the body
  ValueId s = b.Add(Op::Load, 4, {}, sum);
  b.Add(Op::Store, 1, {b.Add(Op::Add, 4, {s, t})}, sum);
  b.Marker(Op::EndLoop);
  b.Add(Op::Output, 4, {b.Add(Op::Add, 4, {b.Add(Op::Load, 4, {}, sum), pos})}, 0);
  Built out = Build(b, "vs_3_0");
  CHECK(Has(out.out.listing, "loop aL, i0"));
  CHECK(Has(out.out.listing, "defi i0, 4, 1, 1, 0"));
  CHECK(Has(out.out.listing, "c0[aL]"));
  vm::Constants k;
  for (int r = 0; r < 6; ++r) k.f.push_back({float(r), 1, float(r * r), -1});
  auto input = [](int l) { return std::array<float, 4>{float(l), 0.5f, -2, 1}; };
  auto res = Run(out, k, input);
  for (int l = 0; l < vm::kLanes; ++l) {
    auto in = input(l);
    for (int c = 0; c < 4; ++c) {
      float want = 0;
      for (int e = 1; e <= 4; ++e) want += k.f[size_t(e)][size_t(c)] * (in[size_t(c)] * 3);
      CHECK(res[size_t(l)][size_t(c)] == want + in[size_t(c)]);
    }
  }
}

TEST_CASE("ps_2_a: predication (setp_comp, (p0), (!p0)) for an if on a computed condition") {
  Ir b;
  b.f.stage = isa::ShaderType::Pixel;
  b.Input("TEXCOORD");
  b.Output("COLOR");
  ValueId uv = b.Add(Op::Input, 4, {}, 0);
  int r = b.Var(4);
  ValueId x = b.Swz(uv, {0});
  ValueId cond = b.Add(Op::Cmp, 1, {b.Add(Op::Add, 1, {x, b.Const({-0.5f, 0, 0, 0}, 1)}), b.Const({1, 0, 0, 0}, 1),
                                    b.Const({0, 0, 0, 0}, 1)});  // x >= 0.5
  b.Marker(Op::If, {cond});
  b.Add(Op::Store, 1, {b.Add(Op::Mul, 4, {uv, uv})}, r);
  b.Marker(Op::Else);
  b.Add(Op::Store, 1, {b.Const({0.25f, 0.5f, 0.75f, 1}, 4)}, r);
  b.Marker(Op::EndIf);
  b.Add(Op::Output, 4, {b.Add(Op::Load, 4, {}, r)}, 0);
  Built out = Build(b, "ps_2_a");
  CHECK(Has(out.out.listing, "setp_ne p0"));
  CHECK(Has(out.out.listing, "(p0) mul"));
  CHECK(Has(out.out.listing, "(!p0) mov"));
  CHECK_FALSE(Has(out.out.listing, "if_"));
  auto input = [](int l) { return std::array<float, 4>{float(l) / 16, 0.25f + float(l) / 32, 2, -1}; };
  auto res = Run(out, {}, input);
  for (int l = 0; l < vm::kLanes; ++l) {
    auto in = input(l);
    std::array<float, 4> want = in[0] >= 0.5f ? std::array<float, 4>{in[0] * in[0], in[1] * in[1], 4, 1}
                                              : std::array<float, 4>{0.25f, 0.5f, 0.75f, 1};
    for (int c = 0; c < 4; ++c) CHECK(res[size_t(l)][size_t(c)] == want[size_t(c)]);
  }
}

TEST_CASE("variables: a loaded value read after the variable is written is copied first") {
  Ir b;
  b.Input("POSITION");
  b.Output("POSITION");
  int v = b.Var(4);
  ValueId pos = b.Add(Op::Input, 4, {}, 0);
  b.Add(Op::Store, 1, {pos}, v);
  ValueId old = b.Add(Op::Load, 4, {}, v);
  b.Add(Op::Store, 1, {b.Add(Op::Mul, 4, {old, b.Const({5, 5, 5, 5}, 4)})}, v);
  ValueId now = b.Add(Op::Load, 4, {}, v);
  b.Add(Op::Output, 4, {b.Add(Op::Add, 4, {now, old})}, 0);  // 5 pos + pos
  Built out = Build(b, "vs_2_0");
  auto input = [](int l) { return std::array<float, 4>{float(l), 1, -2, 0.5f}; };
  auto res = Run(out, {}, input);
  for (int l = 0; l < vm::kLanes; ++l)
    for (int c = 0; c < 4; ++c) CHECK(res[size_t(l)][size_t(c)] == input(l)[size_t(c)] * 6);
}

TEST_CASE("ps_3_0: a texture read with a computed coordinate in a dynamic branch moves before it (X4121)") {
  Ir b;
  b.f.stage = isa::ShaderType::Pixel;
  int tex = b.Uniform("Tex", ir::Uniform::Kind::Sampler2D);
  b.f.uniforms[size_t(tex)].cls = ir::Uniform::Class::Object;
  b.f.uniforms[size_t(tex)].typeText = "sampler2D";
  b.Input("TEXCOORD");
  b.Output("COLOR");
  ValueId uv = b.Add(Op::Input, 4, {}, 0);
  ValueId p = b.Add(Op::Mul, 2, {b.Swz(uv, {0, 1}), b.Const({2, 2, 0, 0}, 2)});
  int r = b.Var(4);
  b.Add(Op::Store, 1, {b.Const({0, 0, 0, 0}, 4)}, r);
  b.Marker(Op::If, {b.Add(Op::Cmp, 1, {b.Swz(uv, {0}), b.Const({1, 0, 0, 0}, 1), b.Const({0, 0, 0, 0}, 1)})});
  b.Add(Op::Store, 1, {b.Add(Op::Tex, 4, {p}, tex, 2)}, r);
  b.Marker(Op::EndIf);
  b.Add(Op::Output, 4, {b.Add(Op::Load, 4, {}, r)}, 0);
  Built out = Build(b, "ps_3_0");
  CHECK(Has(out.diags, "warning X4121"));
  size_t tl = out.out.listing.find("texld"), il = out.out.listing.find("if_ne");
  REQUIRE(tl != std::string::npos);
  REQUIRE(il != std::string::npos);
  CHECK(tl < il);
}

TEST_CASE("flow nesting limits come from the profile data and the checker reports them") {
  // vs_2_0 allows loops nested 1 deep (static flow depth 1 in profiles.def), vs_3_0 4
  Ir b;
  b.Input("POSITION");
  b.Output("POSITION");
  int v = b.Var(4);
  ValueId pos = b.Add(Op::Input, 4, {}, 0);
  b.Add(Op::Store, 1, {pos}, v);
  int outer = b.Loop(2), inner = b.Loop(3);
  b.Marker(Op::Loop, {}, outer);
  b.Marker(Op::Loop, {}, inner);
  ValueId x = b.Add(Op::Load, 4, {}, v);
  b.Add(Op::Store, 1, {b.Add(Op::Add, 4, {x, x})}, v);
  b.Marker(Op::EndLoop);
  b.Marker(Op::EndLoop);
  b.Add(Op::Output, 4, {b.Add(Op::Load, 4, {}, v)}, 0);
  SourceManager sm;
  DiagEngine diags(sm);
  const profiles::Profile* vs20 = profiles::FindProfile("vs_2_0");
  auto sel = codegen::Select(b.f, *vs20, diags);
  REQUIRE(sel);
  codegen::AllocateRegisters(*sel);
  codegen::Output o = codegen::Emit(b.f, *sel, *vs20, "");
  auto check = profiles::Check(o.program, *vs20);
  CHECK(check.usage.loopDepth == 2);
  REQUIRE_FALSE(check.Fits());
  CHECK(check.violations[0].code == 4564);
  CHECK(Has(check.violations[0].message, "loops nested 2 deep. Max. allowed by the target (vs_2_0) is 1."));
  // 64 = 2 * 2 * ... : x doubled 6 times
  Built run = Build(b, "vs_3_0");
  auto res = Run(run, {}, [](int l) { return std::array<float, 4>{float(l), 1, 0, 0}; });
  CHECK(res[3][0] == 3 * 64.f);
  CHECK(res[3][1] == 64.f);
}

TEST_CASE("the VM loader validates flow-control nesting against the profile data of the version") {
  auto load = [](const std::string& text) {
    isa::AsmError ae;
    auto prog = isa::Assemble(text, ae);
    INFO(ae.message);
    REQUIRE(prog);
    std::string err;
    auto p = vm::Load(isa::Encode(*prog), err);
    return err;
  };
  auto reps = [](const std::string& version, int n) {
    std::string s = version + "\ndefi i0, 2, 0, 1, 0\n";
    for (int k = 0; k < n; ++k) s += "rep i0\n";
    for (int k = 0; k < n; ++k) s += "endrep\n";
    return s;
  };
  CHECK(load(reps("vs_2_0", 1)).empty());
  CHECK(Has(load(reps("vs_2_0", 2)), "loops nested 2 deep; vs_2_0 allows 1"));
  CHECK(load(reps("vs_3_0", 4)).empty());
  CHECK(Has(load(reps("vs_3_0", 5)), "loops nested 5 deep; vs_3_0 allows 4"));
  CHECK(load(reps("ps_2_x", 4)).empty());  // ps_2_sw / caps allow 4
}

TEST_CASE("the fit report shows flow-control nesting against the profile limits") {
  driver::FitEntry e;
  e.label = e.entry = "main";
  e.stage = isa::ShaderType::Vertex;
  driver::FitRow row;
  row.profile = "vs_2_0";
  row.limits = *profiles::FindProfile("vs_2_0");
  row.compiled = true;
  row.usage.loopDepth = 2;
  row.usage.staticIfDepth = 1;
  row.usage.staticFlowCount = 3;
  e.rows.push_back(row);
  std::string text = driver::FormatFit("f.hlsl", {e}, nullptr, false);
  CHECK(Has(text, "vs_2_0   flow control: loops 2/1, if b# 1/unlimited, dynamic 0/0, static flow instructions 3/16"));
  std::string json = driver::FormatFit("f.hlsl", {e}, nullptr, true);
  CHECK(Has(json, "\"loopDepth\": 2"));
  CHECK(Has(json, "\"loopDepthLimit\": 1"));
  CHECK(Has(json, "\"staticFlowCountLimit\": 16"));
}

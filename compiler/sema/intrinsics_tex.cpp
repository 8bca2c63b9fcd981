// Texture sampling and derivative intrinsics:
//   tex1D/tex2D/tex3D/texCUBE(s, t)              texld (a vertex shader samples only with texldl: X4532)
//   tex*D(s, t, ddx, ddy), tex*Dgrad(s, t, ...)  texldd (profiles with gradients: ps_2_a, ps_2_x caps, ps_3_0)
//   tex*Dproj(s, float4)                         texldp: t.xyz / t.w (ps_2_0 and up)
//   tex*Dbias(s, float4)                         texldb: level of detail + t.w (ps_2_0 and up)
//   tex*Dlod(s, float4)                          texldl: level t.w (ps_3_0, vs_3_0)
//   ddx, ddy, fwidth = abs(ddx) + abs(ddy)       dsx/dsy (profiles with gradients)
// The profile restrictions are checked where code is generated (X4532 for what the profile cannot do, like fxc,
// only for the expressions the shader's result depends on), except vs_3_0's plain sampling, checked here.
#include <fmt/format.h>

#include "compiler/sema/intrinsics_table.h"
#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

namespace {

struct TexForm {
  int dim = 0;       // ir::kTex1D, kTex2D, kTexVolume, kTexCube
  int control = 0;   // 0, ir::kTexLod, kTexProj, kTexBias
  bool grad = false; // tex*Dgrad
};

// "tex2Dproj" -> {2D, proj}; false for names that are not sampling intrinsics.
bool ParseTex(const std::string& name, TexForm& f) {
  static constexpr std::pair<const char*, int> kDims[] = {
      {"tex1D", ir::kTex1D}, {"tex2D", ir::kTex2D}, {"tex3D", ir::kTexVolume}, {"texCUBE", ir::kTexCube}};
  for (const auto& [prefix, dim] : kDims) {
    std::string_view p(prefix);
    if (name.compare(0, p.size(), p) != 0) continue;
    std::string rest = name.substr(p.size());
    f.dim = dim;
    if (rest.empty()) return true;
    if (rest == "lod") f.control = ir::kTexLod;
    else if (rest == "proj") f.control = ir::kTexProj;
    else if (rest == "bias") f.control = ir::kTexBias;
    else if (rest == "grad") f.grad = true;
    else return false;
    return true;
  }
  return false;
}

// The sampler types a dimension accepts: its own and the untyped `sampler` (sampler_state, SamplerState).
bool SamplerFits(const ir::Uniform& u, int dim) {
  using K = ir::Uniform::Kind;
  if (u.typeText == "sampler" || u.typeText == "SamplerState" || u.typeText == "sampler_state") return true;
  switch (dim) {
    case ir::kTex1D: return u.kind == K::Sampler1D;
    case ir::kTex2D: return u.kind == K::Sampler2D;
    case ir::kTexVolume: return u.kind == K::Sampler3D;
    case ir::kTexCube: return u.kind == K::SamplerCube;
    default: return false;
  }
}

}  // namespace

namespace {
Val Tex(IntrinsicCall& c) { return c.L.TexIntrinsic(c.name, c.args, c.call); }
using A = IntrinsicArgs;
using P = IntrinsicProfile;
// tex*D(s, t) and tex*D(s, t, ddx, ddy); the controlled forms take (s, float4); grad (s, t, ddx, ddy)
constexpr IntrinsicDef kTex[] = {
    {"tex1D", 2, 4, A::SamplerFirst, P::Any, Tex},
    {"tex1Dproj", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex1Dbias", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex1Dlod", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex1Dgrad", 4, 4, A::SamplerFirst, P::Any, Tex},
    {"tex2D", 2, 4, A::SamplerFirst, P::Any, Tex},
    {"tex2Dproj", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex2Dbias", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex2Dlod", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex2Dgrad", 4, 4, A::SamplerFirst, P::Any, Tex},
    {"tex3D", 2, 4, A::SamplerFirst, P::Any, Tex},
    {"tex3Dproj", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex3Dbias", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex3Dlod", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"tex3Dgrad", 4, 4, A::SamplerFirst, P::Any, Tex},
    {"texCUBE", 2, 4, A::SamplerFirst, P::Any, Tex},
    {"texCUBEproj", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"texCUBEbias", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"texCUBElod", 2, 2, A::SamplerFirst, P::Any, Tex},
    {"texCUBEgrad", 4, 4, A::SamplerFirst, P::Any, Tex},
    {"ddx", 1, 1, A::Numeric, P::Any, Tex},
    {"ddy", 1, 1, A::Numeric, P::Any, Tex},
    {"fwidth", 1, 1, A::Numeric, P::Any, Tex},
};
}  // namespace

std::span<const IntrinsicDef> TexIntrinsics() { return kTex; }

Val Lowerer::TexIntrinsic(const std::string& name, std::vector<Val>& args, const ast::Expr& call) {
  using ir::Op;
  const SourceLoc& loc = call.loc;
  auto noMatch = [&](const std::string& why) {
    diags_.Error(loc, 3013, fmt::format("'{}': no matching {} parameter intrinsic function{}", name, args.size(), why));
    return Error();
  };
  if (name == "ddx" || name == "ddy" || name == "fwidth") {
    if (args.size() != 1) return noMatch("");
    Val x = args[0];
    if (!x.type.IsNumeric() || x.comps.empty()) return noMatch(fmt::format(" ('{}' argument)", x.type.Name()));
    if (x.type.base != Base::Half) x.type.base = Base::Float;
    x.type.isConst = false;
    x = Convert(args[0], x.type, loc, true);
    if (name == "ddx") return Map(Op::Dsx, x, loc);
    if (name == "ddy") return Map(Op::Dsy, x, loc);
    // one statement per instruction: argument evaluation order is unspecified (gcc and clang differ), and the
    // listing must not depend on the compiler hlslc was built with
    Val dx = Map(Op::Abs, Map(Op::Dsx, x, loc), loc);
    Val dy = Map(Op::Abs, Map(Op::Dsy, x, loc), loc);
    return Map2(Op::Add, dx, dy, loc);
  }
  TexForm form;
  ParseTex(name, form);
  // tex2D(s, t) and tex2D(s, t, ddx, ddy); tex2Dgrad(s, t, ddx, ddy); the controlled forms (s, float4)
  bool grad = form.grad || args.size() == 4;
  size_t want = grad ? 4 : 2;
  if (args.size() != want || (form.control && grad)) return noMatch("");
  if (args[0].object == kAmbiguousObject) {
    diags_.Error(call.args[0]->loc, 3512, "a sampler must be chosen by a literal expression: this sampler variable "
                                          "was assigned another sampler under a run-time condition (an if or loop "
                                          "before this)");
    return Error();
  }
  if (args[0].object < 0 || args[0].type.base != Base::Sampler) {
    diags_.Error(call.args[0]->loc, 3013, fmt::format("'{}': no matching {} parameter intrinsic function (first "
                                                      "argument must be a sampler)", name, args.size()));
    return Error();
  }
  const int part = args[0].object & ((1 << kObjectMemberShift) - 1);
  ir::Uniform u = func_.uniforms[size_t(part)];
  // member bits only mean something on a struct uniform's sampler part (a plain sampler has one register)
  const int member = u.samplerMembers.empty() ? 0 : args[0].object >> kObjectMemberShift;
  if (!u.samplerMembers.empty()) {  // a struct uniform's sampler member: its own type
    if (size_t(member) >= u.samplerMembers.size()) return noMatch("");
    u.kind = u.samplerMembers[size_t(member)].kind;
    u.typeText = u.samplerMembers[size_t(member)].typeText;
  }
  if (!SamplerFits(u, form.dim)) return noMatch(fmt::format(" ('{}' argument)", u.typeText));
  for (size_t i = 1; i < args.size(); ++i)
    if (!args[i].type.IsNumeric() || args[i].comps.empty())
      return noMatch(fmt::format(" ('{}' argument)", args[i].type.Name()));
  // vs_3_0 samples only with texldl (there is no texld in a vertex shader): anything else is fxc's X4532, as
  // below vs_3_0 (where code generation reports it)
  if (form.control != ir::kTexLod && req_.stage == isa::ShaderType::Vertex && req_.shaderMajor >= 3) {
    diags_.Error(loc, 4532, "cannot map expression to vertex shader instruction set");
    return Error();
  }
  int param2 = form.dim | form.control;
  int n = ir::TexCoordWidth(param2);
  std::vector<ir::ValueId> ops;
  for (size_t i = 1; i < args.size(); ++i) {
    Val v = Convert(args[i], Type::Vector(Base::Float, n), call.args[i]->loc, false);
    if (v.IsError()) return Error();
    ops.push_back(Materialize(v, loc));
  }
  ir::Inst t;
  t.op = grad ? Op::TexGrad : Op::Tex;
  t.width = 4;
  t.args = ops;
  t.param = part;
  t.param2 = param2 | (member << ir::kTexSamplerShift);
  t.loc = loc;
  return FromValue(b_.Add(t), Type::Vector(Base::Float, 4));
}

}  // namespace hlslc::sema

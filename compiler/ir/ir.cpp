#include "compiler/ir/ir.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace hlslc::ir {

const char* OpName(Op op) {
  static constexpr const char* kNames[] = {
#define IR_OP(name, text, arity) text,
#include "compiler/ir/ir_ops.def"
#undef IR_OP
  };
  return kNames[size_t(op)];
}

ValueId Builder::Add(Inst inst) {
  if (auto folded = Evaluate(f_, inst)) {
    Inst c;
    c.op = Op::Const;
    c.width = inst.width;
    c.f = *folded;
    c.loc = inst.loc;
    f_.insts.push_back(c);
  } else {
    f_.insts.push_back(std::move(inst));
  }
  return ValueId(f_.insts.size() - 1);
}

ValueId Builder::Const(std::array<float, 4> v, int width, const SourceLoc& loc) {
  Inst i;
  i.op = Op::Const;
  i.width = uint8_t(width);
  for (int k = width; k < 4; ++k) v[size_t(k)] = 0;
  i.f = v;
  i.loc = loc;
  return Add(i);
}

ValueId Builder::Unary(Op op, ValueId a, int width, const SourceLoc& loc) {
  Inst i;
  i.op = op;
  i.width = uint8_t(width);
  i.args = {a};
  i.loc = loc;
  return Add(i);
}

ValueId Builder::Binary(Op op, ValueId a, ValueId b, int width, const SourceLoc& loc) {
  Inst i;
  i.op = op;
  i.width = uint8_t(width);
  i.args = {a, b};
  i.loc = loc;
  return Add(i);
}

ValueId Builder::Ternary(Op op, ValueId a, ValueId b, ValueId c, int width, const SourceLoc& loc) {
  Inst i;
  i.op = op;
  i.width = uint8_t(width);
  i.args = {a, b, c};
  i.loc = loc;
  return Add(i);
}

ValueId Builder::Swizzle(ValueId a, const std::vector<uint8_t>& comps, const SourceLoc& loc) {
  const Inst& src = f_.insts[a];
  bool identity = comps.size() == src.width;
  for (size_t k = 0; k < comps.size(); ++k) identity = identity && comps[k] == k;
  if (identity) return a;
  Inst i;
  i.op = Op::Swizzle;
  i.width = uint8_t(comps.size());
  for (size_t k = 0; k < comps.size(); ++k) i.swz[k] = comps[k];
  i.args = {a};
  i.loc = loc;
  return Add(i);
}

ValueId Builder::Compose(const std::vector<ValueId>& parts, const SourceLoc& loc) {
  if (parts.size() == 1) return parts[0];
  Inst i;
  i.op = Op::Compose;
  int w = 0;
  for (ValueId p : parts) w += f_.insts[p].width;
  i.width = uint8_t(w);
  i.args = parts;
  i.loc = loc;
  return Add(i);
}

ValueId Builder::Gather(const std::vector<CompRef>& comps, const SourceLoc& loc) {
  bool allConst = !comps.empty();
  for (const CompRef& c : comps) allConst = allConst && f_.insts[c.id].op == Op::Const;
  if (allConst) {
    std::array<float, 4> v{};
    for (size_t k = 0; k < comps.size() && k < 4; ++k) v[k] = f_.insts[comps[k].id].f[comps[k].c];
    return Const(v, int(comps.size()), loc);
  }
  std::vector<ValueId> parts;
  for (size_t i = 0; i < comps.size();) {
    size_t j = i;
    std::vector<uint8_t> swz;
    while (j < comps.size() && comps[j].id == comps[i].id && swz.size() < 4) swz.push_back(comps[j++].c);
    parts.push_back(Swizzle(comps[i].id, swz, loc));
    i = j;
  }
  return Compose(parts, loc);
}

namespace {
float Comp(const Inst& c, int k) { return c.width == 1 ? c.f[0] : c.f[size_t(k)]; }

constexpr float kMax = std::numeric_limits<float>::max();

// The VM's instruction rules (vm/exec/machine.cpp; docs/vm.md), each in float.
float Rcp(float a) { return a == 0 ? kMax : (a == 1 ? 1 : 1 / a); }
float Rsq(float a) {
  a = std::fabs(a);
  return a == 0 ? kMax : (a == 1 ? 1 : 1 / std::sqrt(a));
}
float Log2(float a) {
  a = std::fabs(a);
  return a == 0 ? -kMax : std::log2(a);
}
float Fraction(float a) {  // frc stays below 1 (x - floor(x) rounds to 1 for tiny negative x)
  float r = a - std::floor(a);
  return r >= 1.0f ? 0x1.fffffep-1f : r;
}
float Min(float a, float b) { return a < b ? a : b; }
float Max(float a, float b) { return a >= b ? a : b; }

// nrm: v / |v| with power-of-two scaling where the squared length leaves the normal range (VM Normalize).
void Normalize(const std::array<float, 4>& v, std::array<float, 4>& r) {
  float x = v[0], y = v[1], z = v[2];
  float f = x * x + y * y + z * z;
  if (f == 0 || !(f >= std::numeric_limits<float>::min()) || std::isinf(f)) {
    float m = std::fmax(std::fabs(x), std::fmax(std::fabs(y), std::fabs(z)));
    if (m == 0 || std::isnan(f) || std::isinf(m)) {
      float s = f == 0 ? 0 : 1 / std::sqrt(f);
      r = {x * s, y * s, z * s, 0};
      return;
    }
    int e;
    std::frexp(m, &e);
    x = std::ldexp(x, -e), y = std::ldexp(y, -e), z = std::ldexp(z, -e);
    float s = 1 / std::sqrt(x * x + y * y + z * z);
    r = {x * s, y * s, z * s, 0};
    return;
  }
  float s = 1 / std::sqrt(f);
  r = {x * s, y * s, z * s, 0};
}

// abs where the instruction is missing: max(x, -x) (so abs(-0) is -0 there).
float AbsOn(float a, const EvalTarget& t) { return t.abs ? std::fabs(a) : Max(a, -a); }

// pow(a, b) = |a|^b as the target computes it: pow-expand's multiplications of |a| (the base as it is when the
// exponent is even, or the base is not negative), the pow instruction, or exp2(b * log2(a)) where pow is missing.
float PowOn(float a, float b, const EvalTarget& t) {
  if (t.powExpand)
    if (int k = PowExpandExponent(b)) return PowChain((k & 1) && std::signbit(a) ? AbsOn(a, t) : a, k);
  if (t.pow) return std::pow(std::fabs(a), b);
  return std::exp2(b * Log2(a));
}

std::optional<std::array<float, 4>> EvaluateOn(const Function& f, const Inst& inst, const EvalTarget& t) {
  auto arg = [&](size_t n) -> const Inst& { return f.insts[inst.args[n]]; };
  std::array<float, 4> r{};
  const int w = inst.width;
  switch (inst.op) {
    case Op::Swizzle:
      for (int k = 0; k < w; ++k) r[size_t(k)] = arg(0).f[inst.swz[size_t(k)]];
      return r;
    case Op::Compose: {
      int k = 0;
      for (size_t n = 0; n < inst.args.size(); ++n)
        for (int c = 0; c < arg(n).width && k < 4; ++c) r[size_t(k++)] = arg(n).f[size_t(c)];
      return r;
    }
    case Op::Dot: {
      const auto& a = arg(0).f;
      const auto& b = arg(1).f;
      if (arg(0).width == 2) {  // code generation: mul + add
        r[0] = a[0] * b[0] + a[1] * b[1];
        return r;
      }
      float s = 0;  // dp3/dp4 sum from 0 (so a sum of -0 products is +0)
      for (int k = 0; k < arg(0).width; ++k) s += a[size_t(k)] * b[size_t(k)];
      r[0] = s;
      return r;
    }
    case Op::Cross: {
      auto& a = arg(0).f;
      auto& b = arg(1).f;
      r = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0], 0};
      return r;
    }
    case Op::Sincos: {  // the VM: cos and sin in float
      float a = arg(0).f[0];
      r = {std::cos(a), std::sin(a), 0, 0};
      return r;
    }
    case Op::Nrm: {
      const auto& a = arg(0).f;
      if (t.nrm) {
        Normalize(a, r);
      } else {  // legalize: v * rsq(dot(v, v))
        float d = 0;
        for (int k = 0; k < 3; ++k) d += a[size_t(k)] * a[size_t(k)];
        float s = Rsq(d);
        for (int k = 0; k < 3; ++k) r[size_t(k)] = a[size_t(k)] * s;
      }
      r[3] = 0;
      return r;
    }
    default: break;
  }
  for (int k = 0; k < w; ++k) {
    float a = inst.args.size() > 0 ? Comp(arg(0), k) : 0;
    float b = inst.args.size() > 1 ? Comp(arg(1), k) : 0;
    float c = inst.args.size() > 2 ? Comp(arg(2), k) : 0;
    float v = 0;
    switch (inst.op) {
      case Op::Neg: v = -a; break;
      case Op::Abs: v = AbsOn(a, t); break;
      case Op::Sat: v = a > 1 ? 1 : (a > 0 ? a : 0); break;
      case Op::Rcp: v = Rcp(a); break;
      case Op::Rsq: v = Rsq(a); break;
      case Op::Exp2: v = std::exp2(a); break;
      case Op::Log2: v = Log2(a); break;
      case Op::Frc: v = Fraction(a); break;
      case Op::Add: v = a + b; break;
      case Op::Mul: v = a * b; break;
      case Op::Min: v = Min(a, b); break;
      case Op::Max: v = Max(a, b); break;
      case Op::Pow: v = PowOn(a, b, t); break;
      case Op::Slt:  // where slt is missing: cmp(a - b, 0, 1)
        v = t.slt ? (a < b ? 1.f : 0.f) : (a + -b >= 0 ? 0.f : 1.f);
        break;
      case Op::Sge:
        v = t.slt ? (a >= b ? 1.f : 0.f) : (a + -b >= 0 ? 1.f : 0.f);
        break;
      case Op::Mad: v = a * b + c; break;
      case Op::Lrp:  // lrp, or legalize's mad(a, b - c, c): the same operations; select-fold's cmp picks
        v = t.selectExact && (a == 0.f || a == 1.f) ? (a == 0.f ? c : b) : a * (b - c) + c;
        break;
      case Op::Cmp:  // where cmp is missing: lrp(sge(a, 0), b, c)
        if (t.cmp) {
          v = a >= 0 ? b : c;
        } else {
          float s = a >= 0 ? 1.f : 0.f;
          v = s * (b - c) + c;
        }
        break;
      default: return std::nullopt;
    }
    r[size_t(k)] = v;
  }
  return r;
}

bool SameBits(const std::array<float, 4>& a, const std::array<float, 4>& b, int width) {
  return std::memcmp(a.data(), b.data(), sizeof(float) * size_t(width)) == 0;
}
}  // namespace

int PowExpandExponent(float n) { return n == std::floor(n) && n >= 1 && n <= 16 ? int(n) : 0; }

float PowChain(float x, int k) {
  float result = 0, square = x;
  bool have = false;
  while (k) {
    if (k & 1) {
      result = have ? result * square : square;
      have = true;
    }
    k >>= 1;
    if (k) square = square * square;
  }
  return result;
}

std::optional<std::array<float, 4>> Evaluate(const Function& f, const Inst& inst, const EvalTarget* target) {
  if (!HasValue(inst.op) || inst.op == Op::Input || inst.op == Op::Uniform || inst.op == Op::Tex ||
      inst.op == Op::Const)
    return std::nullopt;
  for (ValueId a : inst.args)
    if (a >= f.insts.size() || f.insts[a].op != Op::Const) return std::nullopt;
  if (target) return EvaluateOn(f, inst, *target);
  // Profile unknown: every way a profile computes the operation must give the same bits.
  std::vector<EvalTarget> variants(1);
  auto split = [&](bool EvalTarget::*flag) {
    size_t n = variants.size();
    for (size_t i = 0; i < n; ++i) {
      EvalTarget v = variants[i];
      v.*flag = false;
      variants.push_back(v);
    }
  };
  switch (inst.op) {
    case Op::Slt: case Op::Sge: split(&EvalTarget::slt); break;
    case Op::Cmp: split(&EvalTarget::cmp); break;
    case Op::Nrm: split(&EvalTarget::nrm); break;
    case Op::Abs: split(&EvalTarget::abs); break;
    case Op::Lrp: split(&EvalTarget::selectExact); break;
    case Op::Pow:
      split(&EvalTarget::pow);
      split(&EvalTarget::abs);
      split(&EvalTarget::powExpand);
      break;
    default: break;
  }
  auto first = EvaluateOn(f, inst, variants[0]);
  if (!first) return std::nullopt;
  for (size_t i = 1; i < variants.size(); ++i) {
    auto other = EvaluateOn(f, inst, variants[i]);
    if (!other || !SameBits(*first, *other, inst.width)) return std::nullopt;
  }
  return first;
}

std::string Print(const Function& f) {
  std::string out;
  int depth = 0;  // blocks open: their instructions are indented
  for (size_t i = 0; i < f.insts.size(); ++i) {
    const Inst& in = f.insts[i];
    if (in.dead) continue;
    bool closes = in.op == Op::Else || in.op == Op::EndIf || in.op == Op::EndLoop;
    std::string line(size_t(2 * std::max(0, closes ? depth - 1 : depth)), ' ');
    if (in.op == Op::If || in.op == Op::Loop) ++depth;
    if ((in.op == Op::EndIf || in.op == Op::EndLoop) && depth > 0) --depth;
    line += HasValue(in.op) ? fmt::format("%{}:{} = {}", i, int(in.width), OpName(in.op)) : std::string(OpName(in.op));
    switch (in.op) {
      case Op::Const:
        for (int k = 0; k < in.width; ++k) line += (k ? ", " : " ") + isa::FormatFloat(in.f[size_t(k)]);
        break;
      case Op::Input: line += fmt::format(" {}{}", f.inputs[size_t(in.param)].semantic, f.inputs[size_t(in.param)].index); break;
      case Op::Uniform: line += fmt::format(" {}[{}]", f.uniforms[size_t(in.param)].name, in.param2); break;
      case Op::Output: line += fmt::format(" {}{}", f.outputs[size_t(in.param)].semantic, f.outputs[size_t(in.param)].index); break;
      case Op::Tex:
      case Op::TexGrad:
        line += fmt::format(" {}{}{}{}{}", f.uniforms[size_t(in.param)].name,
                            TexDimension(in.param2) == kTex1D ? " 1d" : TexDimension(in.param2) == kTexVolume ? " 3d" : "",
                            TexExplicitLod(in.param2) ? " lod" : "", TexProjected(in.param2) ? " proj" : "",
                            TexBiased(in.param2) ? " bias" : "");
        break;
      case Op::UniformIndexed:
        out += line + fmt::format(" {}[{} + %{}]{}\n", f.uniforms[size_t(in.param)].name, in.param2, in.args[0], in.partial ? " pp" : "");
        continue;
      case Op::Load:
      case Op::Store: {
        // load v[n] / load v[n + %i]; store v[n], %x / store v[n + %i], %x
        const Inst* idx = nullptr;
        size_t ix = in.op == Op::Load ? 0 : 1;
        if (ix < in.args.size()) idx = &f.insts[in.args[ix]];
        line += idx ? fmt::format(" {}[{} + %{}]", f.vars[size_t(in.param)].name, in.param2, in.args[ix])
                    : fmt::format(" {}[{}]", f.vars[size_t(in.param)].name, in.param2);
        if (in.op == Op::Store) line += fmt::format(", %{}", in.args[0]);
        if (in.partial && in.op == Op::Load) line += " pp";
        out += line + "\n";
        continue;
      }
      case Op::Loop: {
        const LoopInfo& l = f.loops[size_t(in.param)];
        line += l.tripUniform >= 0 ? fmt::format(" #{} trip={}[{}]", in.param, f.uniforms[size_t(l.tripUniform)].name, l.tripUniformReg)
                                   : fmt::format(" #{} trip={}", in.param, l.trip);
        if (l.usesIndex) line += fmt::format(" index={}+k*{}", l.start, l.step);
        if (l.boundOnly) line += " bound";
        if (l.hint == FlowHint::Unroll) line += " unroll";
        break;
      }
      case Op::LoopIndex: line += fmt::format(" #{}", in.param); break;
      default: break;
    }
    for (size_t a = 0; a < in.args.size(); ++a) line += fmt::format("{}%{}", a || in.op == Op::Output || in.op == Op::Tex || in.op == Op::TexGrad ? ", " : " ", in.args[a]);
    if (in.op == Op::Swizzle) {
      line += ".";
      for (int k = 0; k < in.width; ++k) line += "xyzw"[in.swz[size_t(k)] & 3];
    }
    if (in.partial && HasValue(in.op)) line += " pp";
    out += line + "\n";
  }
  return out;
}

void Compact(Function& f) {
  // Nothing dead: the list is already compact (the pipeline calls this after every pass, most change nothing).
  bool anyDead = false;
  for (const Inst& in : f.insts) anyDead = anyDead || in.dead;
  if (!anyDead) return;
  // In place: each live instruction moves down to its new index (never past a live one), no second list.
  std::vector<ValueId> remap(f.insts.size(), 0);
  size_t w = 0;
  for (size_t i = 0; i < f.insts.size(); ++i) {
    if (f.insts[i].dead) continue;
    if (w != i) f.insts[w] = std::move(f.insts[i]);
    for (ValueId& a : f.insts[w].args) a = remap[a];
    remap[i] = ValueId(w);
    ++w;
  }
  f.insts.resize(w);
}

std::vector<int> UseCounts(const Function& f) {
  std::vector<int> uses(f.insts.size(), 0);
  for (const Inst& in : f.insts)
    if (!in.dead)
      for (ValueId a : in.args) ++uses[a];
  return uses;
}

}  // namespace hlslc::ir

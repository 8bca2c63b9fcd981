// libFuzzer target: raw bytes as D3D9 bytecode -> vm::Load (decode, validate, pre-decode) -> a few batches on
// the Machine (several execution masks, constants, every sampler bound) -> a tiny draw (8x8 quad) through
// vm/raster with a matching fixed shader on the other stage.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common.h"
#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"
#include "vm/isa/isa.h"
#include "vm/raster/pipeline.h"

using namespace hlslc;

namespace {

vm::Program AssembleOrDie(const char* text) {
  isa::AsmError ae;
  auto p = isa::Assemble(text, ae);
  if (!p) fuzz::Fail(std::string("harness shader does not assemble: ") + ae.message);
  std::string err;
  auto v = vm::Load(isa::Encode(*p), err);
  if (!v) fuzz::Fail("harness shader does not load: " + err);
  return std::move(*v);
}

// Vertex shaders that pass the position through and write every varying a pixel shader of that version reads.
const vm::Program& PassThroughVs2() {
  static const vm::Program p = AssembleOrDie(
      "vs_2_0\n dcl_position v0\n dcl_texcoord v1\n mov oPos, v0\n"
      " mov oT0, v1\n mov oT1, v1.yxzw\n mov oT2, v1\n mov oT3, v1\n mov oT4, v1\n mov oT5, v1\n mov oT6, v1\n"
      " mov oT7, v1\n mov oD0, v1\n mov oD1, v1.wzyx\n");
  return p;
}
// ps_3_0 inputs carry any usage: built from the pixel shader's declarations.
std::optional<vm::Program> PassThroughVs3(const vm::Program& ps) {
  std::string text = "vs_3_0\n dcl_position v0\n dcl_texcoord v1\n dcl_position o0\n mov o0, v0\n";
  int k = 1;
  for (const auto& d : ps.decls) {
    if (d.file == vm::File::Sampler) continue;
    if (k > 11) return std::nullopt;
    if (d.usage == isa::DclUsage::Position && d.usageIndex == 0) continue;
    text += " dcl_" + std::string(isa::UsageName(d.usage)) + std::to_string(d.usageIndex) + " o" + std::to_string(k) + "\n";
    text += " mov o" + std::to_string(k) + ", v1\n";
    ++k;
  }
  isa::AsmError ae;
  auto p = isa::Assemble(text, ae);
  if (!p) return std::nullopt;
  std::string err;
  return vm::Load(isa::Encode(*p), err);
}
const vm::Program& SimplePs(bool sm3) {
  static const vm::Program p2 = AssembleOrDie("ps_2_0\n def c0, 1, 0.5, 0.25, 1\n mov oC0, c0\n");
  static const vm::Program p3 = AssembleOrDie("ps_3_0\n def c0, 1, 0.5, 0.25, 1\n mov oC0, c0\n");
  return sm3 ? p3 : p2;
}

vm::Texture MakeTexture(int faces) {
  vm::Texture t;
  t.width = t.height = 4;
  t.faces = faces;
  for (int s = 4; s >= 1; s /= 2) {
    std::vector<float> level(size_t(faces) * size_t(s) * size_t(s) * 4);
    for (size_t i = 0; i < level.size(); ++i) level[i] = float((i * 37) % 17) / 16.f;
    t.mips.push_back(std::move(level));
  }
  return t;
}

// Inputs and constants. An input whose size is 2 mod 4 (two bytes after the last token) gets the extreme set
// (huge values whose derivatives overflow to inf, tiny ones), the others moderate values only.
const float kModerate[] = {0.f, 1.f, -1.f, 0.5f, -0.f, 2.f, 3.75f, -2.5f, 1e-3f, 100.f, 0.25f, -0.125f, 7.f, 1e4f, -1e-3f, 0.75f};
const float kExtreme[] = {0.f, 1.f, -1.f, 0.5f, -0.f, 2.f, 3.75f, -2.5f, 1e-3f, 100.f, 0.25f, -0.125f, 7.f, 1e20f, -1e-20f, 0.75f};
const float* kValues = kModerate;

vm::Constants MakeConstants() {
  vm::Constants c;
  c.f.resize(256);
  c.i.resize(16);
  c.b.resize(16);
  for (size_t r = 0; r < c.f.size(); ++r)
    for (size_t k = 0; k < 4; ++k) c.f[r][k] = kValues[(r * 4 + k) % 16];
  for (size_t r = 0; r < c.i.size(); ++r) c.i[r] = {int32_t(r % 5), int32_t(r % 3), int32_t(r % 2) + 1, 0};
  for (size_t r = 0; r < c.b.size(); ++r) c.b[r] = (r % 3) == 1;
  return c;
}

void BindSamplers(const vm::Program& p, std::array<vm::SamplerState, 16>& s) {
  static const vm::Texture tex2d = MakeTexture(1), cube = MakeTexture(6);
  for (int i = 0; i < 16; ++i) {
    s[size_t(i)].texture = &tex2d;
    s[size_t(i)].minFilter = i % 2 ? vm::Filter::Point : vm::Filter::Linear;
    s[size_t(i)].magFilter = i % 3 ? vm::Filter::Linear : vm::Filter::Point;
    s[size_t(i)].mipFilter = vm::Filter(i % 3);
    s[size_t(i)].u = vm::Address(i % 3);
    s[size_t(i)].v = vm::Address((i / 3) % 3);
  }
  for (const auto& d : p.decls)
    if (d.file == vm::File::Sampler && d.index >= 0 && d.index < 16 && d.sampler == isa::SamplerType::Cube)
      s[size_t(d.index)].texture = &cube;
}

void RunBatches(const vm::Program& p) {
  vm::Constants c = MakeConstants();
  std::array<vm::SamplerState, 16> samplers{};
  BindSamplers(p, samplers);
  vm::Machine m(p);
  m.SetConstants(&c);
  m.SetSamplers(&samplers);
  m.stepLimit = 1u << 16;
  for (uint32_t mask : {0xFFFFu, 0x000Fu, 0x8421u}) {
    m.Reset();
    for (const auto& d : p.decls) {
      if (d.file != vm::File::Input && d.file != vm::File::Texture) continue;
      vm::Vec& r = m.Reg(d.file, d.index);
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < vm::kLanes; ++l) r[size_t(k)][size_t(l)] = kValues[size_t(l + k + int(mask)) % 16] * float(l + 1) / 8.f;
    }
    m.liveMask = mask;
    (void)m.Run();
  }
  // the other numeric models (docs/vm.md "Precision models and numeric rules"): the rounding paths, the double
  // engine and math mode d3d9, each once with every lane live
  for (vm::Numerics n : {vm::Numerics{vm::Precision::Fp24, vm::MathMode::D3D9, vm::ZeroTimesInf::Zero},
                         vm::Numerics{vm::Precision::Fp16, vm::MathMode::Exact, vm::ZeroTimesInf::Nan},
                         vm::Numerics{vm::Precision::Pp, vm::MathMode::D3D9, vm::ZeroTimesInf::Nan},
                         vm::Numerics{vm::Precision::Ref, vm::MathMode::Exact, vm::ZeroTimesInf::Zero}}) {
    m.SetNumerics(n);
    for (const auto& d : p.decls) {
      if (d.file != vm::File::Input && d.file != vm::File::Texture) continue;
      vm::Vec& r = m.Reg(d.file, d.index);
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < vm::kLanes; ++l) r[size_t(k)][size_t(l)] = kValues[size_t(l + k) % 16] * float(l + 1) / 8.f;
    }
    m.liveMask = 0xFFFFu;
    (void)m.Run();
  }
}

void TinyDraw(const vm::Program& p) {
  vm::ShaderBinding vb, pb;
  std::optional<vm::Program> vs3;
  vm::Mesh mesh;
  auto attr = [&](isa::DclUsage u, int index) {
    for (const auto& a : mesh.attributes)
      if (a.usage == u && a.index == index) return;
    vm::Attribute a{u, index, {}};
    const std::array<std::array<float, 4>, 4> corners{{{-1, 1, 0, 1}, {1, 1, 0, 1}, {-1, -1, 0, 1}, {1, -1, 0, 1}}};
    for (const auto& c : corners) a.data.push_back(u == isa::DclUsage::Position ? c : std::array<float, 4>{(c[0] + 1) / 2, (1 - c[1]) / 2, 0.5f, 1});
    mesh.attributes.push_back(std::move(a));
  };
  attr(isa::DclUsage::Position, 0);
  attr(isa::DclUsage::TexCoord, 0);
  if (p.version.IsPixel()) {
    if (p.version.major >= 3) {
      vs3 = PassThroughVs3(p);
      if (!vs3) return;
      vb.program = &*vs3;
    } else {
      vb.program = &PassThroughVs2();
    }
    pb.program = &p;
  } else {
    vb.program = &p;
    pb.program = &SimplePs(p.version.major >= 3);
    for (const auto& d : p.decls)
      if (d.file == vm::File::Input) attr(d.usage, d.usageIndex);
  }
  mesh.indices = {0, 1, 2, 2, 1, 3};
  vb.constants = pb.constants = MakeConstants();
  BindSamplers(*vb.program, vb.samplers);
  BindSamplers(*pb.program, pb.samplers);
  vm::Target target;
  target.Resize(8, 8, {0, 0, 0, 1});
  vm::DrawStats stats;
  std::string err;
  (void)vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, err);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4 || size > (1 << 16)) return 0;
  std::vector<uint32_t> tokens(size / 4);
  std::memcpy(tokens.data(), data, tokens.size() * 4);
  std::string err;
  auto p = vm::Load(tokens, err);
  if (!p) return 0;
  kValues = size % 4 == 2 ? kExtreme : kModerate;
  RunBatches(*p);
  TinyDraw(*p);
  return 0;
}

// Rendering a scene: compiling or loading the shaders, binding parameters (by name, register, standard semantic
// or the source's default value), textures and samplers, the mesh, and the draw on the virtual GPU.
#include "compiler/scene/scene.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>

#include "compiler/driver/driver.h"
#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/support/files.h"
#include "vm/isa/ctab.h"

namespace hlslc::scene {

namespace {

std::string Upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool IsBytecode(const std::string& path) {
  for (const char* ext : {".bin", ".fxo", ".vso", ".pso", ".cso"})
    if (path.size() > std::strlen(ext) && path.compare(path.size() - std::strlen(ext), std::strlen(ext), ext) == 0) return true;
  return false;
}

struct Compiled {
  std::string file;  // for messages
  std::vector<uint32_t> tokens;
  vm::Program program;
  bool hasTable = false;  // bytecode may come without a constant table
  std::vector<isa::ConstantInfo> table;
};

void ReadTable(Compiled& c) {
  isa::DecodeError de;
  if (auto p = isa::Decode(c.tokens, de))
    if (auto t = isa::ReadConstantTable(*p)) {
      c.hasTable = true;
      c.table = *t;
    }
}

// Default values of global parameters (float3 Atten = {1, 0, 0};), from the source: literal numbers, initializer
// lists and constructors of them. The constant table carries no defaults, so the source is parsed for them.
using Defaults = std::map<std::string, std::vector<float>>;

using Defines = std::vector<std::pair<std::string, std::string>>;

bool Flatten(const ast::Expr& e, std::vector<float>& out) {
  std::vector<double> d;
  if (!ast::FlattenLiterals(e, d)) return false;
  out.insert(out.end(), d.begin(), d.end());
  return true;
}

void CollectDefaults(const std::string& file, const std::string& source, const FileReader& read, Defaults& out) {
  SourceManager sm;
  DiagEngine diags(sm);
  PreprocessOptions ppo;
  ppo.readFile = read;
  Preprocessor pp(sm, diags, ppo);
  std::vector<Token> tokens = pp.Run(file, source);
  if (diags.HasErrors()) return;
  ast::TranslationUnit unit = Parse(tokens, diags);
  if (diags.HasErrors()) return;
  for (const ast::VarDecl& v : unit.vars) {
    if (!v.init || (v.mods & ast::kStatic) || v.samplerState) continue;
    std::vector<float> values;
    if (Flatten(*v.init, values) && !values.empty()) out[v.name] = values;
  }
}

bool Compile(const std::string& file, const std::string& source, const std::string& profile, const std::string& entry,
             const FileReader& read, Compiled& out, std::string& diagnostics, std::string& error,
             const Defines& defines = {}) {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = file;
  o.target = profile;
  o.entry = entry;
  o.defines = defines;
  o.readFile = read;
  driver::CompileResult r = driver::Compile(source, o, sm, diags);
  diagnostics += diags.FormatAll(DiagFormat::Fxc, false);
  if (!r.ok || r.shaders.empty()) {
    error = fmt::format("cannot compile {} ({} {})", file, profile, entry);
    return false;
  }
  out.file = file;
  out.tokens = r.shaders[0].tokens;
  auto p = vm::Load(out.tokens, error);
  if (!p) {
    error = fmt::format("{}: {}", file, error);
    return false;
  }
  out.program = std::move(*p);
  ReadTable(out);
  return true;
}

bool LoadShader(const ShaderSource& s, const FileReader& read, Compiled& out, Defaults& defaults, std::string& diagnostics,
                std::string& error, const Defines& defines) {
  auto data = read(s.file);
  if (!data) {
    error = fmt::format("cannot open '{}': {}", s.file, std::strerror(errno));
    return false;
  }
  out.file = s.file;
  if (IsBytecode(s.file)) {
    if (data->size() % 4) {
      error = fmt::format("'{}': size is not a multiple of 4 bytes", s.file);
      return false;
    }
    out.tokens.resize(data->size() / 4);
    std::memcpy(out.tokens.data(), data->data(), data->size());
    auto p = vm::Load(out.tokens, error);
    if (!p) {
      error = fmt::format("'{}': {}", s.file, error);
      return false;
    }
    out.program = std::move(*p);
    ReadTable(out);
    return true;
  }
  CollectDefaults(s.file, *data, read, defaults);
  return Compile(s.file, *data, s.profile, s.entry, read, out, diagnostics, error, defines);
}

}  // namespace

// Values of the standard semantics (FX Composer / DXSAS names).
std::optional<std::vector<float>> SemanticValue(const std::string& semantic, const Scene& sc) {
  std::string s = Upper(semantic);
  Mat4 world = Identity();
  for (size_t k = 0; k < 3; ++k) world[3][k] = sc.worldOffset[k];  // row-vector convention: translation in row 3
  Mat4 view = LookAtRH(sc.eye, sc.target, sc.up);
  Mat4 proj = PerspectiveFovRH(sc.fovDegrees * 3.14159265f / 180, float(sc.width) / float(sc.height), sc.zNear, sc.zFar);
  if (s == "VIEWPOSITION" || s == "CAMERAPOSITION") return std::vector<float>{sc.eye[0], sc.eye[1], sc.eye[2], 1};
  bool inverse = false, transpose = false;
  auto strip = [&](const char* suffix, bool& flag) {
    size_t n = std::strlen(suffix);
    if (s.size() > n && s.compare(s.size() - n, n, suffix) == 0) {
      s.resize(s.size() - n);
      flag = true;
    }
  };
  strip("TRANSPOSE", transpose);
  strip("INVERSE", inverse);
  Mat4 m;
  if (s == "WORLD") m = world;
  else if (s == "VIEW") m = view;
  else if (s == "PROJECTION") m = proj;
  else if (s == "WORLDVIEW") m = Multiply(world, view);
  else if (s == "VIEWPROJECTION") m = Multiply(view, proj);
  else if (s == "WORLDVIEWPROJECTION") m = Multiply(Multiply(world, view), proj);
  else return std::nullopt;
  if (inverse) {
    auto inv = Inverse(m);
    if (!inv) return std::nullopt;
    m = *inv;
  }
  if (transpose) m = Transpose(m);
  std::vector<float> v;
  for (auto& row : m)
    for (float x : row) v.push_back(x);
  return v;
}

bool MakeMesh(const Scene& sc, vm::Mesh& mesh, std::string& error) {
  bool quad = sc.quad || (sc.effect.empty() && sc.vs.file.empty());
  if (quad || sc.meshKind == "quad") mesh = MakeQuad();
  else if (sc.meshKind == "sphere") mesh = MakeSphere(sc.segments[0], sc.segments[1], sc.radius);
  else if (sc.meshKind == "plane") mesh = MakePlane(sc.size);
  else if (sc.meshKind == "cube") mesh = MakeCube(sc.size);
  else if (sc.meshKind == "torus") mesh = MakeTorus(sc.segments[0], sc.segments[1], sc.radius, sc.minorRadius);
  else if (sc.meshKind == "obj") {
    if (!LoadObj(sc.meshFile, mesh, error)) return false;
  } else {
    error = fmt::format("unknown mesh type '{}' (quad, sphere, plane, cube, torus, obj)", sc.meshKind);
    return false;
  }
  return true;
}

namespace {

bool IsRegisterName(const std::string& n, const char* files = "cib") {
  return n.size() > 1 && std::strchr(files, n[0]) &&
         std::all_of(n.begin() + 1, n.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
}

// "scene.toml(12): error: msg" when the binding came from a scene file (Render adds "error: " to the others).
std::string Located(const std::string& where, const std::string& msg) {
  return where.empty() ? msg : where + ": error: " + msg;
}

std::string TypeText(const isa::ConstantInfo& c) {
  std::string t = c.type == 1 ? "bool" : c.type == 2 ? "int" : "float";
  if (c.cls == 1) t += std::to_string(c.columns);
  if (c.cls == 2 || c.cls == 3) t += fmt::format("{}x{}", c.rows, c.columns);
  if (c.elements > 1) t += fmt::format("[{}]", c.elements);
  return t;
}

void Put(vm::ShaderBinding& b, int set, int reg, const std::array<float, 4>& v) {
  if (set == 0) {
    if (b.constants.b.size() <= size_t(reg)) b.constants.b.resize(size_t(reg) + 1);
    b.constants.b[size_t(reg)] = v[0] != 0;
  } else if (set == 1) {
    if (b.constants.i.size() <= size_t(reg)) b.constants.i.resize(size_t(reg) + 1);
    for (size_t j = 0; j < 4; ++j) b.constants.i[size_t(reg)][j] = int32_t(v[j]);
  } else {
    if (b.constants.f.size() <= size_t(reg)) b.constants.f.resize(size_t(reg) + 1);
    b.constants.f[size_t(reg)] = v;
  }
}

// Uploads `values` for one constant-table parameter. Values come element by element, each row by row
// (rows x columns); a row may also be padded to 4 values (matrices: 16 per element, as the standard semantics
// give them). Each array element starts a new register: float3 LightPos[4] takes 12 values in 4 registers.
bool Upload(const isa::ConstantInfo& c, std::vector<float> values, const std::string& where, vm::ShaderBinding& b,
            std::string& error) {
  const size_t E = size_t(std::max(1, c.elements)), R = size_t(std::max(1, c.rows)), C = size_t(std::max(1, c.columns));
  const bool matrix = c.cls == 2 || c.cls == 3;
  const size_t per = R * C;
  size_t perElem = 0;
  if (values.size() == per * E) perElem = per;
  else if (values.size() == 4 * R * E) perElem = 4 * R;  // rows padded to 4 (a 4x4 semantic for a float4x3)
  else if (matrix && values.size() == 16 * E) perElem = 16;
  if (!perElem) {
    error = Located(where, fmt::format("parameter '{}' ({}) takes {} values, got {}", c.name, TypeText(c), per * E, values.size()));
    return false;
  }
  const size_t stride = perElem == per ? C : 4;  // values per row
  const int regsPerElem = c.cls == 3 ? int(C) : int(R);
  for (size_t e = 0; e < E; ++e)
    for (int r = 0; r < regsPerElem; ++r) {
      int reg = int(e) * regsPerElem + r;
      if (reg >= c.registerCount) return true;  // the compiler allocates only the part the code reads
      // an int4 register's components the parameter does not cover are (0, 0, 1, 0), as ID3DXConstantTable
      // sets them: `int n` is (n, 0, 1, 0), the start 0 and step 1 of a `loop aL, i#` over it
      std::array<float, 4> v{0, 0, c.registerSet == 1 ? 1.0f : 0.0f, 0};
      for (size_t k = 0; k < 4; ++k) {
        size_t i = c.cls == 3 ? k : size_t(r), j = c.cls == 3 ? size_t(r) : k;
        if (i < R && j < C) v[k] = values[e * perElem + i * stride + j];
      }
      Put(b, c.registerSet, c.registerIndex + reg, v);
    }
  return true;
}

bool Bind(const Scene& sc, const std::vector<Param>& params, const Defaults& defaults, const Compiled& shader,
          const char* stage, vm::ShaderBinding& b, std::string& error) {
  b.program = &shader.program;
  const std::vector<isa::ConstantInfo>& table = shader.table;
  std::vector<bool> bound(table.size(), false);
  for (const Param& prm : params) {
    std::vector<float> values = prm.values;
    if (!prm.semantic.empty()) {
      auto v = SemanticValue(prm.semantic, sc);
      if (!v) {
        error = Located(prm.where, fmt::format("parameter '{}': unknown semantic '{}'", prm.name, prm.semantic));
        return false;
      }
      values = *v;
    }
    // Register bindings c#, i#, b#: 4 values a register. They satisfy the constant-table parameters that live
    // in those registers.
    if (IsRegisterName(prm.name)) {
      int set = prm.name[0] == 'b' ? 0 : prm.name[0] == 'i' ? 1 : 2;
      long long r0 = prm.name.size() > 6 ? 1 << 20 : std::strtoll(prm.name.c_str() + 1, nullptr, 10);
      int count = std::max(1, int((values.size() + 3) / 4));
      int reg = int(std::min(r0, 1LL << 20));
      if (int64_t(reg) + count > 8192) {
        error = Located(prm.where, fmt::format("parameter '{}': register out of range", prm.name));
        return false;
      }
      for (int k = 0; k < count; ++k) {
        std::array<float, 4> v{0, 0, 0, 0};
        for (size_t j = 0; j < 4 && size_t(k) * 4 + j < values.size(); ++j) v[j] = values[size_t(k) * 4 + j];
        Put(b, set, reg + k, v);
      }
      for (size_t t = 0; t < table.size(); ++t)
        if (table[t].registerSet == set && table[t].registerIndex < reg + count &&
            reg < table[t].registerIndex + std::max(1, table[t].registerCount))
          bound[t] = true;
      continue;
    }
    for (size_t t = 0; t < table.size(); ++t) {
      const isa::ConstantInfo& c = table[t];
      if (c.name != prm.name) continue;
      bound[t] = true;
      if (c.registerSet == 3) {
        // a struct uniform with sampler members has a numeric entry of the same name too: the values are its
        bool numeric = std::any_of(table.begin(), table.end(),
                                   [&](const isa::ConstantInfo& o) { return o.name == c.name && o.registerSet != 3; });
        if (numeric) continue;
        error = Located(prm.where, fmt::format("parameter '{}' is a sampler: bind it with a [textures.{}] table", prm.name, prm.name));
        return false;
      }
      if (!Upload(c, values, prm.where, b, error)) return false;
    }
  }
  for (size_t t = 0; t < table.size(); ++t) {
    if (bound[t] || table[t].registerSet == 3) continue;
    auto d = defaults.find(table[t].name);
    if (d == defaults.end()) {
      error = fmt::format("{} shader parameter '{}' has no binding in the scene (and no default value)", stage, table[t].name);
      return false;
    }
    std::vector<float> values = d->second;
    size_t n = size_t(std::max(1, table[t].elements)) * size_t(std::max(1, table[t].rows)) * size_t(std::max(1, table[t].columns));
    if (values.size() == 1) values.assign(n, values[0]);  // float3 k = 0.5;
    if (!Upload(table[t], values, "", b, error)) {
      error = fmt::format("default value of {} shader parameter '{}': {}", stage, table[t].name, error);
      return false;
    }
  }
  return true;
}

// The quad's vertex shader: position, and every pixel shader input (one output per semantic) gets the quad's
// texture coordinate (u, v, 0, 1). vPos and vFace are not vertex shader outputs (the pipeline supplies them), and
// a ps_3_0 input with the POSITION0 usage reads the position output.
std::string PassThroughVS(const vm::Program& ps) {
  std::string outs, body;
  std::vector<std::string> seen{"POSITION0"};
  int k = 0;
  for (const auto& d : ps.decls) {
    if (d.file != vm::File::Input && d.file != vm::File::Texture) continue;  // not samplers, vPos, vFace
    std::string sem = ps.version.major >= 3 ? fmt::format("{}{}", Upper(isa::UsageName(d.usage)), d.usageIndex)
                      : d.file == vm::File::Texture ? fmt::format("TEXCOORD{}", d.index)
                                                    : fmt::format("COLOR{}", d.index);
    if (std::find(seen.begin(), seen.end(), sem) != seen.end()) continue;
    seen.push_back(sem);
    outs += fmt::format("  float4 v{} : {};\n", k, sem);
    body += fmt::format("  o.v{} = float4(t, 0, 1);\n", k);
    ++k;
  }
  return "struct O {\n  float4 p : POSITION;\n" + outs + "};\nO main(float4 p : POSITION, float2 t : TEXCOORD0)\n{\n  O o;\n  o.p = p;\n" + body + "  return o;\n}\n";
}

vm::Filter ParseFilter(const std::string& v, vm::Filter dflt) {
  std::string u = Upper(v);
  if (u == "POINT") return vm::Filter::Point;
  if (u == "LINEAR" || u == "ANISOTROPIC" || u == "GAUSSIANQUAD" || u == "PYRAMIDALQUAD") return vm::Filter::Linear;
  if (u == "NONE") return vm::Filter::None;
  return dflt;
}

vm::Address ParseAddress(const std::string& v, vm::Address dflt) {
  std::string u = Upper(v);
  if (u == "WRAP") return vm::Address::Wrap;
  if (u == "CLAMP" || u == "BORDER") return vm::Address::Clamp;
  if (u == "MIRROR" || u == "MIRRORONCE") return vm::Address::Mirror;
  return dflt;
}

void ApplyStates(const driver::CompileResult::SamplerInfo* es, const TextureDesc& td, vm::SamplerState& st) {
  if (es)
    for (const auto& [name, value] : es->states) {
      std::string n = Upper(name);
      if (n == "MINFILTER") st.minFilter = ParseFilter(value, st.minFilter);
      else if (n == "MAGFILTER") st.magFilter = ParseFilter(value, st.magFilter);
      else if (n == "MIPFILTER") st.mipFilter = ParseFilter(value, st.mipFilter);
      else if (n == "ADDRESSU") st.u = ParseAddress(value, st.u);
      else if (n == "ADDRESSV") st.v = ParseAddress(value, st.v);
      else if (n == "ADDRESSW") st.w = ParseAddress(value, st.w);
    }
  if (!td.minFilter.empty()) st.minFilter = ParseFilter(td.minFilter, st.minFilter);
  if (!td.magFilter.empty()) st.magFilter = ParseFilter(td.magFilter, st.magFilter);
  if (!td.mipFilter.empty()) st.mipFilter = ParseFilter(td.mipFilter, st.mipFilter);
  if (!td.addressU.empty()) st.u = ParseAddress(td.addressU, st.u);
  if (!td.addressV.empty()) st.v = ParseAddress(td.addressV, st.v);
}

bool AttachTexture(const TextureDesc& td, const driver::CompileResult::SamplerInfo* es, vm::SamplerState& st,
                   std::deque<vm::Texture>& store, std::string& error) {
  vm::Texture& tex = store.emplace_back();
  if (!MakeTexture(td, tex, error)) {
    error = Located(td.where, error);
    return false;
  }
  st.texture = &tex;
  ApplyStates(es, td, st);
  return true;
}

// Samplers of one shader: the texture comes from the scene's [textures.<sampler>] or, for an effect sampler
// with Texture = <T>, from [textures.<T>], or by register ([textures.s0], --texture s0=checker: the sampler
// the shader declares as s0, with or without a constant table); states from the effect's sampler_state, then
// the scene's overrides. `used[i]`: sc.textures[i] was bound.
bool BindSamplers(const Scene& sc, const std::vector<driver::CompileResult::SamplerInfo>& effectSamplers,
                  const Compiled& shader, vm::ShaderBinding& b, std::deque<vm::Texture>& store, std::vector<bool>& used,
                  std::string& error) {
  std::array<bool, 16> byRegister{};
  for (size_t i = 0; i < sc.textures.size(); ++i) {
    const TextureDesc& td = sc.textures[i];
    if (!IsRegisterName(td.name, "s")) continue;
    int reg = td.name.size() > 3 ? 99 : std::atoi(td.name.c_str() + 1);
    bool declared = false;
    for (const auto& d : shader.program.decls) declared = declared || (d.file == vm::File::Sampler && d.index == reg);
    if (!declared || reg >= 16) continue;
    if (!AttachTexture(td, nullptr, b.samplers[size_t(reg)], store, error)) return false;
    byRegister[size_t(reg)] = true;
    used[i] = true;
  }
  for (const isa::ConstantInfo& c : shader.table) {
    if (c.registerSet != 3) continue;
    if (c.registerIndex < 0 || c.registerIndex >= 16) {
      error = fmt::format("sampler '{}' is bound to s{}, outside s0-s15", c.name, c.registerIndex);
      return false;
    }
    if (byRegister[size_t(c.registerIndex)]) continue;
    const driver::CompileResult::SamplerInfo* es = nullptr;
    for (const auto& s : effectSamplers)
      if (s.name == c.name) es = &s;
    const TextureDesc* td = nullptr;
    for (size_t i = 0; i < sc.textures.size(); ++i) {
      const TextureDesc& t = sc.textures[i];
      if (t.name == c.name || (es && !es->texture.empty() && t.name == es->texture)) {
        td = &t;
        used[i] = true;
      }
    }
    if (!td) {
      error = fmt::format("sampler '{}' has no texture: add [textures.{}] to the scene (or --texture {}=...)", c.name,
                          es && !es->texture.empty() ? es->texture : c.name, c.name);
      return false;
    }
    if (!AttachTexture(*td, es, b.samplers[size_t(c.registerIndex)], store, error)) return false;
  }
  return true;
}

std::vector<std::string> TableNames(const Compiled& c) {
  std::vector<std::string> names;
  for (const auto& ci : c.table) names.push_back(ci.name);
  return names;
}

// The limits of docs/scenes.md, checked before anything is allocated.
bool CheckLimits(const Scene& sc, std::string& error) {
  if (sc.width < 1 || sc.height < 1 || sc.width > kMaxImageSide || sc.height > kMaxImageSide) {
    error = fmt::format("image size {}x{}: each side must be from 1 to {}", sc.width, sc.height, kMaxImageSide);
    return false;
  }
  if (int64_t(sc.width) * sc.height > kMaxImagePixels) {
    error = fmt::format("image size {}x{} is over the limit of {} pixels ({} Mpixel, e.g. 4096x4096)", sc.width, sc.height,
                        kMaxImagePixels, kMaxImagePixels >> 20);
    return false;
  }
  if (sc.meshKind == "sphere" || sc.meshKind == "torus") {
    if (sc.segments[0] < 3 || sc.segments[1] < 3) {
      error = fmt::format("mesh segments [{}, {}]: each must be at least 3", sc.segments[0], sc.segments[1]);
      return false;
    }
    int64_t verts = int64_t(sc.segments[0] + 1) * int64_t(sc.segments[1] + 1);
    if (verts > kMaxMeshVertices) {
      error = fmt::format("mesh segments [{}, {}] make {} vertices, over the limit of {}", sc.segments[0], sc.segments[1],
                          verts, kMaxMeshVertices);
      return false;
    }
  }
  return true;
}

bool RenderScene(const Scene& sc, RenderResult& out, std::string& error) {
  if (!CheckLimits(sc, error)) return false;
  Compiled vs, ps;
  std::vector<Param> params = sc.params;
  std::vector<driver::CompileResult::SamplerInfo> effectSamplers;
  std::deque<vm::Texture> textures;
  Defaults defaults;
  const FileReader read = sc.readFile ? sc.readFile : FileReader(ReadFile);
  if (!sc.effect.empty()) {
    std::string src;
    driver::CompileResult r;
    if (!CompileEffect(sc, src, r, out.diagnostics, error)) return false;
    CollectDefaults(sc.effect, src, read, defaults);
    effectSamplers = r.samplers;
    // Parameters with a standard semantic bind themselves unless the scene names them.
    for (const auto& [name, semantic] : r.parameterSemantics) {
      bool named = false;
      for (const Param& p : params) named = named || p.name == name;
      if (!named && SemanticValue(semantic, sc)) params.push_back({name, {}, semantic, ""});
    }
    bool haveVs = false, havePs = false, techniqueFound = false;
    for (const auto& s : r.shaders) {
      if (!sc.technique.empty() && s.technique != sc.technique) continue;
      techniqueFound = true;
      Compiled& c = Upper(s.state) == "VERTEXSHADER" ? vs : ps;
      bool& have = Upper(s.state) == "VERTEXSHADER" ? haveVs : havePs;
      if (have) continue;  // the first pass
      c.file = sc.effect;
      c.tokens = s.tokens;
      auto p = vm::Load(c.tokens, error);
      if (!p) return false;
      c.program = std::move(*p);
      ReadTable(c);
      have = true;
    }
    if (!techniqueFound) {
      error = fmt::format("'{}' has no technique '{}'", sc.effect, sc.technique);
      return false;
    }
    if (!haveVs || !havePs) {
      error = fmt::format("technique '{}' needs a vertex and a pixel shader in its first pass", sc.technique);
      return false;
    }
  } else {
    if (!LoadShader(sc.ps, read, ps, defaults, out.diagnostics, error, sc.defines)) return false;
    if (sc.vs.file.empty()) {
      std::string src = PassThroughVS(ps.program);
      std::string profile = ps.program.version.major >= 3 ? "vs_3_0" : "vs_2_0";
      if (!Compile("<pass-through vertex shader>", src, profile, "main", read, vs, out.diagnostics, error)) return false;
    } else if (!LoadShader(sc.vs, read, vs, defaults, out.diagnostics, error, sc.defines)) {
      return false;
    }
  }
  if (vs.program.version.IsPixel() || !ps.program.version.IsPixel()) {
    error = "the vertex shader slot holds a pixel shader or the other way round";
    return false;
  }
  // A parameter the scene names that neither shader has is an error (a typo would otherwise pass silently).
  std::vector<std::string> known = TableNames(vs), pn = TableNames(ps);
  known.insert(known.end(), pn.begin(), pn.end());
  for (const Param& p : params)
    if (!IsRegisterName(p.name) && std::find(known.begin(), known.end(), p.name) == known.end()) {
      bool semanticOnly = false;
      for (const Param& q : sc.params) semanticOnly = semanticOnly || q.name == p.name;
      if (!semanticOnly || !sc.strictNames) continue;  // automatic bindings of parameters the code does not use
      error = Located(p.where, fmt::format("parameter '{}' is not a parameter of the shaders (they have: {})", p.name,
                                           known.empty() ? std::string("none") : fmt::format("{}", fmt::join(known, ", "))));
      return false;
    }
  vm::ShaderBinding vb, pb;
  if (!Bind(sc, params, defaults, vs, "vertex", vb, error) || !Bind(sc, params, defaults, ps, "pixel", pb, error)) return false;
  std::vector<bool> used(sc.textures.size(), false);
  if (!BindSamplers(sc, effectSamplers, vs, vb, textures, used, error) ||
      !BindSamplers(sc, effectSamplers, ps, pb, textures, used, error))
    return false;
  // A texture that binds to nothing is an error: a misspelt name, or bytecode without a constant table.
  for (size_t i = 0; i < sc.textures.size(); ++i) {
    if (used[i]) continue;
    const TextureDesc& td = sc.textures[i];
    bool effectName = false;
    for (const auto& s : effectSamplers) effectName = effectName || s.name == td.name || s.texture == td.name;
    if (effectName || !sc.strictNames) continue;  // a sampler of the effect that the compiled code does not read
    if (IsRegisterName(td.name, "s")) {
      error = Located(td.where, fmt::format("texture '{}': neither shader declares sampler {}", td.name, td.name));
    } else if (!ps.hasTable || !vs.hasTable) {
      const Compiled& c = !ps.hasTable ? ps : vs;
      error = Located(td.where, fmt::format("texture '{}': '{}' has no constant table, so textures cannot bind by name; "
                                            "bind by sampler register instead (s0=...)", td.name, c.file));
    } else {
      error = Located(td.where, fmt::format("texture '{}' is not a sampler or texture of the shaders", td.name));
    }
    return false;
  }
  vm::Mesh mesh;
  const bool quad = sc.quad || (sc.effect.empty() && sc.vs.file.empty());
  if (!MakeMesh(sc, mesh, error)) return false;
  out.vsTokens = vs.tokens;
  out.psTokens = ps.tokens;
  // The draw's wall time (hlslc trade): taken when RenderScene returns, that is after the draw.
  struct DrawTimer {
    double& seconds;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    ~DrawTimer() { seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
  } timer{out.drawSeconds};
  vm::DrawOptions options;
  options.numerics = sc.numerics;
  options.threads = sc.threads;
  if (sc.engine)  // vm/jit: a runner per Machine of the draw (compiled programs are shared, stateless)
    options.runners = [engine = sc.engine](const vm::Program& p, const vm::Numerics& n) { return engine->Prepare(p, n); };
  options.clear = sc.clear;  // the draw clears the target tile by tile (the same pixels as Target::Resize's clear)
  for (int f = 0; f < std::max(1, sc.frames); ++f) {
    auto start = std::chrono::steady_clock::now();
    out.stats = {};
    out.target.SetSize(sc.width, sc.height);
    if (!vm::Draw(mesh, vb, pb, quad ? vm::Cull::None : sc.cull, out.target, out.stats, error, options)) return false;
    out.frameSeconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return true;
}

}  // namespace

Scene WithVariant(const Scene& sc, const Variant& v) {
  Scene s = sc;
  if (!v.ps.file.empty()) {
    s.effect.clear();
    s.technique.clear();
    s.vs = v.vs;
    s.ps = v.ps;
  } else if (!v.effect.empty()) {
    s.effect = v.effect;
    s.technique = v.technique;
    s.vs = s.ps = {};
  } else if (!v.technique.empty()) {
    s.technique = v.technique;
  }
  s.defines.insert(s.defines.end(), v.defines.begin(), v.defines.end());
  if (v.precision) s.numerics.precision = *v.precision;
  if (v.math) s.numerics.math = *v.math;
  s.variants.clear();
  s.reference.clear();
  return s;
}

bool CompileEffect(const Scene& sc, std::string& source, driver::CompileResult& result, std::string& diagnostics,
                   std::string& error) {
  const FileReader read = sc.readFile ? sc.readFile : FileReader(ReadFile);
  auto src = read(sc.effect);
  if (!src) {
    error = fmt::format("cannot open '{}': {}", sc.effect, std::strerror(errno));
    return false;
  }
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = sc.effect;
  o.target = "fx_2_0";
  o.readFile = read;
  o.defines = sc.defines;
  result = driver::Compile(*src, o, sm, diags);
  diagnostics += diags.FormatAll(DiagFormat::Fxc, false);
  source = std::move(*src);
  if (!result.ok) {
    error = fmt::format("cannot compile '{}'", sc.effect);
    return false;
  }
  return true;
}

bool Render(const Scene& sc, RenderResult& out, std::string& error) {
  if (RenderScene(sc, out, error)) return true;
  if (error.find(": error: ") == std::string::npos) error = "error: " + error;
  return false;
}

}  // namespace hlslc::scene

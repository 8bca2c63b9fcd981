#include "compiler/scene/scene.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <png.h>

// Header-only and without exceptions: no exception crosses into our code (the .so is built with them).
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include <cctype>
#include <deque>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/driver/driver.h"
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
  std::vector<uint32_t> tokens;
  vm::Program program;
};

bool Compile(const std::string& file, const std::string& source, const std::string& profile, const std::string& entry,
             Compiled& out, std::string& diagnostics, std::string& error) {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = file;
  o.target = profile;
  o.entry = entry;
  o.readFile = ReadFile;
  driver::CompileResult r = driver::Compile(source, o, sm, diags);
  diagnostics += diags.FormatAll(DiagFormat::Fxc, false);
  if (!r.ok || r.shaders.empty()) {
    error = fmt::format("cannot compile {} ({} {})", file, profile, entry);
    return false;
  }
  out.tokens = r.shaders[0].tokens;
  auto p = vm::Load(out.tokens, error);
  if (!p) return false;
  out.program = std::move(*p);
  return true;
}

bool LoadShader(const ShaderSource& s, Compiled& out, std::string& diagnostics, std::string& error) {
  auto data = ReadFile(s.file);
  if (!data) {
    error = fmt::format("cannot open '{}'", s.file);
    return false;
  }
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
    return true;
  }
  return Compile(s.file, *data, s.profile, s.entry, out, diagnostics, error);
}

// Values of the standard semantics (FX Composer / DXSAS names).
std::optional<std::vector<float>> SemanticValue(const std::string& semantic, const Scene& sc) {
  std::string s = Upper(semantic);
  Mat4 world = Identity();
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

bool Bind(const Scene& sc, const std::vector<Param>& params, const Compiled& shader, const char* stage,
          vm::ShaderBinding& b, std::string& error) {
  b.program = &shader.program;
  isa::Program decoded;
  isa::DecodeError de;
  auto p = isa::Decode(shader.tokens, de);
  std::vector<isa::ConstantInfo> table;
  if (p)
    if (auto t = isa::ReadConstantTable(*p)) table = *t;
  std::vector<bool> bound(table.size(), false);
  auto setF = [&](int reg, std::array<float, 4> v) {
    if (b.constants.f.size() <= size_t(reg)) b.constants.f.resize(size_t(reg) + 1);
    b.constants.f[size_t(reg)] = v;
  };
  for (const Param& prm : params) {
    std::vector<float> values = prm.values;
    if (!prm.semantic.empty()) {
      auto v = SemanticValue(prm.semantic, sc);
      if (!v) {
        error = fmt::format("parameter '{}': unknown semantic '{}'", prm.name, prm.semantic);
        return false;
      }
      values = *v;
    }
    // register bindings: c#, i#, b#
    if (prm.name.size() > 1 && std::strchr("cib", prm.name[0]) &&
        std::all_of(prm.name.begin() + 1, prm.name.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); })) {
      int reg = std::atoi(prm.name.c_str() + 1);
      for (size_t k = 0; k < values.size(); k += 4) {
        std::array<float, 4> v{0, 0, 0, 0};
        for (size_t j = 0; j < 4 && k + j < values.size(); ++j) v[j] = values[k + j];
        int r = reg + int(k / 4);
        if (prm.name[0] == 'c') setF(r, v);
        else if (prm.name[0] == 'i') {
          if (b.constants.i.size() <= size_t(r)) b.constants.i.resize(size_t(r) + 1);
          for (int j = 0; j < 4; ++j) b.constants.i[size_t(r)][size_t(j)] = int32_t(v[size_t(j)]);
        } else {
          if (b.constants.b.size() <= size_t(r)) b.constants.b.resize(size_t(r) + 1);
          b.constants.b[size_t(r)] = v[0] != 0;
        }
      }
      continue;
    }
    for (size_t t = 0; t < table.size(); ++t) {
      const isa::ConstantInfo& c = table[t];
      if (c.name != prm.name) continue;
      bound[t] = true;
      if (c.registerSet == 3) {
        error = fmt::format("parameter '{}' is a sampler: bind it with a [textures.{}] table", prm.name, prm.name);
        return false;
      }
      if (c.cls == 2 || c.cls == 3) {
        // matrix: values are row-major rows x cols; registers hold rows (2) or columns (3)
        int rows = c.rows, cols = c.columns;
        size_t stride = values.size() >= 16 ? 4 : size_t(cols);
        for (int r = 0; r < c.registerCount; ++r) {
          std::array<float, 4> v{0, 0, 0, 0};
          for (int k = 0; k < 4; ++k) {
            int i = c.cls == 3 ? k : r, j = c.cls == 3 ? r : k;
            if (i < rows && j < cols && size_t(i) * stride + size_t(j) < values.size()) v[size_t(k)] = values[size_t(i) * stride + size_t(j)];
          }
          setF(c.registerIndex + r, v);
        }
      } else {
        for (int r = 0; r < c.registerCount; ++r) {
          std::array<float, 4> v{0, 0, 0, 0};
          for (int k = 0; k < 4; ++k)
            if (size_t(r * 4 + k) < values.size()) v[size_t(k)] = values[size_t(r * 4 + k)];
          setF(c.registerIndex + r, v);
        }
      }
    }
  }
  for (size_t t = 0; t < table.size(); ++t)
    if (!bound[t] && table[t].registerSet != 3) {
      error = fmt::format("{} shader parameter '{}' has no binding in the scene", stage, table[t].name);
      return false;
    }
  return true;
}

std::string PassThroughVS(const vm::Program& ps) {
  // Every pixel shader input gets the quad's texture coordinate (u, v, 0, 1).
  std::string outs, body;
  int k = 0;
  for (const auto& d : ps.decls) {
    if (d.file == vm::File::Sampler) continue;
    std::string sem = ps.version.major >= 3 ? fmt::format("{}{}", Upper(isa::UsageName(d.usage)), d.usageIndex)
                      : d.file == vm::File::Texture ? fmt::format("TEXCOORD{}", d.index)
                                                    : fmt::format("COLOR{}", d.index);
    outs += fmt::format("  float4 v{} : {};\n", k, sem);
    body += fmt::format("  o.v{} = float4(t, 0, 1);\n", k);
    ++k;
  }
  return "struct O {\n  float4 p : POSITION;\n" + outs + "};\nO main(float4 p : POSITION, float2 t : TEXCOORD0)\n{\n  O o;\n  o.p = p;\n" + body + "  return o;\n}\n";
}

}  // namespace

bool LoadScene(const std::string& path, Scene& sc, std::string& error) {
  auto parsed = toml::parse_file(path);
  if (!parsed) {
    const auto& e = parsed.error();
    error = fmt::format("{}({},{}): {}", path, e.source().begin.line, e.source().begin.column, e.description());
    return false;
  }
  const toml::table& t = parsed.table();
  sc.baseDir = std::filesystem::path(path).parent_path().string();
  auto rel = [&](const std::string& p) {
    if (p.empty() || p[0] == '/') return p;
    return (std::filesystem::path(sc.baseDir) / p).lexically_normal().string();
  };
  static const char* kKnown[] = {"effect", "technique", "vs", "ps", "size", "clear", "mesh", "camera", "params", "cull", "quad", "textures"};
  for (auto&& [k, v] : t) {
    bool known = false;
    for (const char* n : kKnown) known = known || k.str() == n;
    if (!known) {
      error = fmt::format("{}: unknown key '{}'", path, k.str());
      return false;
    }
  }
  auto num3 = [](const toml::node* n, std::array<float, 3>& out) {
    if (!n || !n->is_array()) return;
    const toml::array& a = *n->as_array();
    for (size_t i = 0; i < 3 && i < a.size(); ++i) out[i] = float(a[i].value<double>().value_or(out[i]));
  };
  sc.effect = t["effect"].value<std::string>().value_or("");
  if (!sc.effect.empty()) sc.effect = rel(sc.effect);
  sc.technique = t["technique"].value<std::string>().value_or("");
  sc.quad = t["quad"].value<bool>().value_or(false);
  for (const char* stage : {"vs", "ps"}) {
    if (const toml::table* st = t[stage].as_table()) {
      ShaderSource& s = std::string(stage) == "vs" ? sc.vs : sc.ps;
      s.file = rel((*st)["file"].value<std::string>().value_or(""));
      s.entry = (*st)["entry"].value<std::string>().value_or("main");
      s.profile = (*st)["profile"].value<std::string>().value_or(std::string(stage) == "vs" ? "vs_2_0" : "ps_2_0");
    }
  }
  if (const toml::array* s = t["size"].as_array(); s && s->size() == 2) {
    sc.width = int(s->get(0)->value<int64_t>().value_or(256));
    sc.height = int(s->get(1)->value<int64_t>().value_or(256));
  }
  if (sc.width <= 0 || sc.height <= 0 || sc.width > 8192 || sc.height > 8192) {
    error = fmt::format("{}: size must be between 1x1 and 8192x8192", path);
    return false;
  }
  if (const toml::array* c = t["clear"].as_array())
    for (size_t i = 0; i < 4 && i < c->size(); ++i) sc.clear[i] = float(c->get(i)->value<double>().value_or(0));
  std::string cull = t["cull"].value<std::string>().value_or("ccw");
  sc.cull = cull == "none" ? vm::Cull::None : cull == "cw" ? vm::Cull::CW : vm::Cull::CCW;
  if (const toml::table* m = t["mesh"].as_table()) {
    sc.meshKind = (*m)["type"].value<std::string>().value_or("sphere");
    if (const toml::array* seg = (*m)["segments"].as_array(); seg && seg->size() == 2)
      sc.segments = {int(seg->get(0)->value<int64_t>().value_or(64)), int(seg->get(1)->value<int64_t>().value_or(32))};
    sc.radius = float((*m)["radius"].value<double>().value_or(1));
    sc.size = float((*m)["size"].value<double>().value_or(2));
    sc.minorRadius = float((*m)["minor_radius"].value<double>().value_or(0.35));
    sc.meshFile = rel((*m)["file"].value<std::string>().value_or(""));
  }
  if (const toml::table* c = t["camera"].as_table()) {
    num3((*c)["eye"].node(), sc.eye);
    num3((*c)["target"].node(), sc.target);
    num3((*c)["up"].node(), sc.up);
    sc.fovDegrees = float((*c)["fov"].value<double>().value_or(50));
    sc.zNear = float((*c)["near"].value<double>().value_or(0.1));
    sc.zFar = float((*c)["far"].value<double>().value_or(100));
  }
  if (const toml::table* ps = t["params"].as_table()) {
    for (auto&& [k, v] : *ps) {
      Param p;
      p.name = std::string(k.str());
      if (auto s = v.value<std::string>()) {
        p.semantic = *s;
      } else if (const toml::array* a = v.as_array()) {
        for (const auto& x : *a) {
          if (const toml::array* inner = x.as_array()) {
            for (const auto& y : *inner) p.values.push_back(float(y.value<double>().value_or(0)));
          } else {
            p.values.push_back(float(x.value<double>().value_or(0)));
          }
        }
      } else if (auto d = v.value<double>()) {
        p.values.push_back(float(*d));
      } else {
        error = fmt::format("{}: parameter '{}' must be a number, an array or a semantic name", path, p.name);
        return false;
      }
      sc.params.push_back(p);
    }
  }
  if (const toml::table* tx = t["textures"].as_table()) {
    for (auto&& [k, v] : *tx) {
      const toml::table* tt = v.as_table();
      if (!tt) {
        error = fmt::format("{}: [textures.{}] must be a table", path, k.str());
        return false;
      }
      TextureDesc d;
      d.name = std::string(k.str());
      d.file = (*tt)["file"].value<std::string>().value_or("");
      d.procedural = (*tt)["procedural"].value<std::string>().value_or(d.file.empty() ? "checker" : "");
      if (const toml::array* s = (*tt)["size"].as_array(); s && s->size() == 2) {
        d.width = int(s->get(0)->value<int64_t>().value_or(256));
        d.height = int(s->get(1)->value<int64_t>().value_or(256));
      }
      d.squares = int((*tt)["squares"].value<int64_t>().value_or(8));
      d.bumpiness = float((*tt)["bumpiness"].value<double>().value_or(0.5));
      auto color = [&](const char* key, std::array<float, 4>& c) {
        if (const toml::array* a = (*tt)[key].as_array())
          for (size_t i = 0; i < 4 && i < a->size(); ++i) c[i] = float(a->get(i)->value<double>().value_or(c[i]));
      };
      color("color_a", d.colorA);
      color("color_b", d.colorB);
      d.minFilter = (*tt)["min_filter"].value<std::string>().value_or("");
      d.magFilter = (*tt)["mag_filter"].value<std::string>().value_or("");
      d.mipFilter = (*tt)["mip_filter"].value<std::string>().value_or("");
      d.addressU = (*tt)["address_u"].value<std::string>().value_or("");
      d.addressV = (*tt)["address_v"].value<std::string>().value_or("");
      sc.textures.push_back(d);
    }
  }
  if (sc.effect.empty() && sc.ps.file.empty()) {
    error = fmt::format("{}: the scene names neither an effect nor a pixel shader", path);
    return false;
  }
  return true;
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

// Samplers of one shader: the texture comes from the scene's [textures.<sampler>] or, for an effect sampler
// with Texture = <T>, from [textures.<T>]; states from the effect's sampler_state, then the scene's overrides.
bool BindSamplers(const Scene& sc, const std::vector<driver::CompileResult::SamplerInfo>& effectSamplers,
                  const Compiled& shader, vm::ShaderBinding& b, std::deque<vm::Texture>& store, std::string& error) {
  isa::DecodeError de;
  auto p = isa::Decode(shader.tokens, de);
  if (!p) return true;
  auto table = isa::ReadConstantTable(*p);
  if (!table) return true;
  for (const isa::ConstantInfo& c : *table) {
    if (c.registerSet != 3) continue;
    const driver::CompileResult::SamplerInfo* es = nullptr;
    for (const auto& s : effectSamplers)
      if (s.name == c.name) es = &s;
    const TextureDesc* td = nullptr;
    for (const TextureDesc& t : sc.textures)
      if (t.name == c.name || (es && !es->texture.empty() && t.name == es->texture)) td = &t;
    if (!td) {
      error = fmt::format("sampler '{}' has no texture: add [textures.{}] to the scene", c.name,
                          es && !es->texture.empty() ? es->texture : c.name);
      return false;
    }
    vm::Texture& tex = store.emplace_back();
    if (!MakeTexture(*td, sc.baseDir, tex, error)) return false;
    if (c.registerIndex < 0 || c.registerIndex >= 16) {
      error = fmt::format("sampler '{}' is bound to s{}, outside s0-s15", c.name, c.registerIndex);
      return false;
    }
    vm::SamplerState& st = b.samplers[size_t(c.registerIndex)];
    st.texture = &tex;
    if (es)
      for (const auto& [name, value] : es->states) {
        std::string n = Upper(name);
        if (n == "MINFILTER") st.minFilter = ParseFilter(value, st.minFilter);
        else if (n == "MAGFILTER") st.magFilter = ParseFilter(value, st.magFilter);
        else if (n == "MIPFILTER") st.mipFilter = ParseFilter(value, st.mipFilter);
        else if (n == "ADDRESSU") st.u = ParseAddress(value, st.u);
        else if (n == "ADDRESSV") st.v = ParseAddress(value, st.v);
      }
    if (!td->minFilter.empty()) st.minFilter = ParseFilter(td->minFilter, st.minFilter);
    if (!td->magFilter.empty()) st.magFilter = ParseFilter(td->magFilter, st.magFilter);
    if (!td->mipFilter.empty()) st.mipFilter = ParseFilter(td->mipFilter, st.mipFilter);
    if (!td->addressU.empty()) st.u = ParseAddress(td->addressU, st.u);
    if (!td->addressV.empty()) st.v = ParseAddress(td->addressV, st.v);
  }
  return true;
}

bool IsRegisterName(const std::string& n) {
  return n.size() > 1 && std::strchr("cib", n[0]) &&
         std::all_of(n.begin() + 1, n.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
}

std::vector<std::string> TableNames(const Compiled& c) {
  std::vector<std::string> names;
  isa::DecodeError de;
  if (auto p = isa::Decode(c.tokens, de))
    if (auto t = isa::ReadConstantTable(*p))
      for (const auto& ci : *t) names.push_back(ci.name);
  return names;
}

bool Render(const Scene& sc, RenderResult& out, std::string& error) {
  Compiled vs, ps;
  std::vector<Param> params = sc.params;
  std::vector<driver::CompileResult::SamplerInfo> effectSamplers;
  std::deque<vm::Texture> textures;
  if (!sc.effect.empty()) {
    auto src = ReadFile(sc.effect);
    if (!src) {
      error = fmt::format("cannot open '{}'", sc.effect);
      return false;
    }
    SourceManager sm;
    DiagEngine diags(sm);
    driver::CompileOptions o;
    o.file = sc.effect;
    o.target = "fx_2_0";
    o.readFile = ReadFile;
    driver::CompileResult r = driver::Compile(*src, o, sm, diags);
    out.diagnostics += diags.FormatAll(DiagFormat::Fxc, false);
    if (!r.ok) {
      error = fmt::format("cannot compile '{}'", sc.effect);
      return false;
    }
    effectSamplers = r.samplers;
    // Parameters with a standard semantic bind themselves unless the scene names them.
    for (const auto& [name, semantic] : r.parameterSemantics) {
      bool named = false;
      for (const Param& p : params) named = named || p.name == name;
      if (!named && SemanticValue(semantic, sc)) params.push_back({name, {}, semantic});
    }
    bool haveVs = false, havePs = false, techniqueFound = false;
    for (const auto& s : r.shaders) {
      if (!sc.technique.empty() && s.technique != sc.technique) continue;
      techniqueFound = true;
      Compiled& c = Upper(s.state) == "VERTEXSHADER" ? vs : ps;
      bool& have = Upper(s.state) == "VERTEXSHADER" ? haveVs : havePs;
      if (have) continue;  // the first pass
      c.tokens = s.tokens;
      auto p = vm::Load(c.tokens, error);
      if (!p) return false;
      c.program = std::move(*p);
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
    if (!LoadShader(sc.ps, ps, out.diagnostics, error)) return false;
    if (sc.quad || sc.vs.file.empty()) {
      std::string src = PassThroughVS(ps.program);
      std::string profile = ps.program.version.major >= 3 ? "vs_3_0" : "vs_2_0";
      if (!Compile("<pass-through vertex shader>", src, profile, "main", vs, out.diagnostics, error)) return false;
    } else if (!LoadShader(sc.vs, vs, out.diagnostics, error)) {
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
      if (!semanticOnly) continue;  // automatic bindings of parameters the compiled code does not use
      error = fmt::format("parameter '{}' is not a parameter of the shaders (they have: {})", p.name,
                          known.empty() ? std::string("none") : fmt::format("{}", fmt::join(known, ", ")));
      return false;
    }
  vm::ShaderBinding vb, pb;
  if (!Bind(sc, params, vs, "vertex", vb, error) || !Bind(sc, params, ps, "pixel", pb, error)) return false;
  if (!BindSamplers(sc, effectSamplers, vs, vb, textures, error) || !BindSamplers(sc, effectSamplers, ps, pb, textures, error))
    return false;
  vm::Mesh mesh;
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
  out.target.Resize(sc.width, sc.height, sc.clear);
  return vm::Draw(mesh, vb, pb, quad ? vm::Cull::None : sc.cull, out.target, out.stats, error);
}

bool WritePng(const std::string& path, const vm::Target& t, std::string& error) {
  // RGB, as a render target is shown on screen; the alpha channel stays available through --probe and .pfm.
  std::vector<uint8_t> px(size_t(t.width) * size_t(t.height) * 3);
  for (size_t i = 0; i < size_t(t.width) * size_t(t.height); ++i)
    for (size_t c = 0; c < 3; ++c) {
      float f = t.rgba[i * 4 + c];
      f = std::isnan(f) ? 0 : std::clamp(f, 0.f, 1.f);
      px[i * 3 + c] = uint8_t(std::lround(f * 255));
    }
  std::string tmp = path + ".hlslc-tmp";
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) {
    error = fmt::format("cannot write '{}'", path);
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::remove(tmp.c_str());
    error = "libpng failed";
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, png_uint_32(t.width), png_uint_32(t.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < t.height; ++y) png_write_row(png, px.data() + size_t(y) * size_t(t.width) * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  bool flushed = std::fclose(fp) == 0;
  if (!flushed || !CommitFile(tmp, path)) {
    error = fmt::format("cannot write '{}'", path);
    return false;
  }
  return true;
}

bool WritePfm(const std::string& path, const vm::Target& t, std::string& error) {
  // PF: RGB floats, bottom row first, negative scale = little endian.
  std::string data = fmt::format("PF\n{} {}\n-1.0\n", t.width, t.height);
  for (int y = t.height - 1; y >= 0; --y)
    for (int x = 0; x < t.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float f = t.rgba[(size_t(y) * size_t(t.width) + size_t(x)) * 4 + size_t(c)];
        char b[4];
        std::memcpy(b, &f, 4);
        data.append(b, 4);
      }
  if (!WriteFileAtomic(path, data)) {
    error = fmt::format("cannot write '{}'", path);
    return false;
  }
  return true;
}

}  // namespace hlslc::scene

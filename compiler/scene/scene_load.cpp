// The TOML scene loader. Every key is checked: its table, its type, its range; an error names the key and its
// line (`scene.toml(12): error: 'size' must be two positive integers [W, H]`).
#include <fmt/format.h>

// Header-only and without exceptions: no exception crosses into our code (the .so is built with them).
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <span>

#include "compiler/scene/scene.h"
#include "compiler/support/files.h"

namespace hlslc::scene {

namespace {

std::string Quoted(std::initializer_list<const char*> names) {
  std::string s;
  for (const char* n : names) s += fmt::format("{}\"{}\"", s.empty() ? "" : ", ", n);
  return s;
}

struct Loader {
  const std::string& path;
  std::string& error;

  std::string Where(const toml::source_region& r) const { return fmt::format("{}({})", path, r.begin.line); }
  bool Fail(const toml::source_region& r, const std::string& msg) {
    error = fmt::format("{}: error: {}", Where(r), msg);
    return false;
  }

  // Every key of `t` must be one of `known`.
  bool Keys(const toml::table& t, const std::string& table, std::initializer_list<const char*> known) {
    for (auto&& [k, v] : t) {
      bool ok = false;
      for (const char* n : known) ok = ok || k.str() == n;
      if (!ok) {
        std::string list;
        for (const char* n : known) list += fmt::format("{}{}", list.empty() ? "" : ", ", n);
        return Fail(k.source(), fmt::format("unknown key '{}'{} (known: {})", k.str(),
                                            table.empty() ? std::string() : " in [" + table + "]", list));
      }
    }
    return true;
  }

  bool String(const toml::table& t, const char* key, std::string& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    if (!n->is_string()) return Fail(n->source(), fmt::format("'{}' must be a string", key));
    out = *n->value<std::string>();
    return true;
  }

  bool Bool(const toml::table& t, const char* key, bool& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    if (!n->is_boolean()) return Fail(n->source(), fmt::format("'{}' must be true or false", key));
    out = *n->value<bool>();
    return true;
  }

  // A number (integer or float); `positive`: > 0.
  bool Number(const toml::table& t, const char* key, float& out, bool positive) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    auto d = n->is_number() ? n->value<double>() : std::nullopt;
    if (!d || !std::isfinite(*d) || (positive && !(*d > 0)))
      return Fail(n->source(), fmt::format("'{}' must be a {}number", key, positive ? "positive " : ""));
    out = float(*d);
    return true;
  }

  // Exactly out.size() numbers.
  bool Numbers(const toml::table& t, const char* key, std::span<float> out, const char* shape) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    const toml::array* a = n->as_array();
    bool ok = a && a->size() == out.size();
    for (size_t i = 0; ok && i < out.size(); ++i) {
      auto d = a->get(i)->is_number() ? a->get(i)->value<double>() : std::nullopt;
      ok = d && std::isfinite(*d);
      if (ok) out[i] = float(*d);
    }
    if (!ok) return Fail(n->source(), fmt::format("'{}' must be {} numbers {}", key, out.size(), shape));
    return true;
  }

  // Two integers in [lo, hi].
  bool Ints2(const toml::table& t, const char* key, std::array<int, 2>& out, int64_t lo, int64_t hi, const std::string& msg) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    const toml::array* a = n->as_array();
    bool ok = a && a->size() == 2;
    std::array<int64_t, 2> v{};
    for (size_t i = 0; ok && i < 2; ++i) {
      ok = a->get(i)->is_integer();
      if (ok) v[i] = *a->get(i)->value<int64_t>();
      ok = ok && v[i] >= lo && v[i] <= hi;
    }
    if (!ok) return Fail(n->source(), fmt::format("'{}' must be {}", key, msg));
    out = {int(v[0]), int(v[1])};
    return true;
  }

  bool Int(const toml::table& t, const char* key, int& out, int64_t lo, int64_t hi) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    auto v = n->is_integer() ? n->value<int64_t>() : std::nullopt;
    if (!v || *v < lo || *v > hi) return Fail(n->source(), fmt::format("'{}' must be an integer from {} to {}", key, lo, hi));
    out = int(*v);
    return true;
  }

  bool Enum(const toml::table& t, const char* key, std::string& out, std::initializer_list<const char*> values) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    std::string s;
    if (n->is_string()) s = *n->value<std::string>();
    bool ok = false;
    for (const char* v : values) ok = ok || s == v;
    if (!ok)
      return Fail(n->source(), fmt::format("'{}' must be one of {}{}", key, Quoted(values),
                                           n->is_string() ? fmt::format(" (got \"{}\")", s) : std::string()));
    out = s;
    return true;
  }

  const toml::table* Table(const toml::table& t, const char* key, bool& ok) {
    const toml::node* n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) {
      ok = Fail(n->source(), fmt::format("'{}' must be a table ([{}])", key, key));
      return nullptr;
    }
    return n->as_table();
  }
};

// Parameter values: a number, a boolean, an array of numbers or of arrays of numbers (matrix rows), or a string
// (a standard semantic).
bool ParamValues(Loader& L, const toml::node& v, const std::string& name, Param& p) {
  auto number = [&](const toml::node& x) {
    if (x.is_boolean()) {
      p.values.push_back(*x.value<bool>() ? 1.f : 0.f);
      return true;
    }
    auto d = x.is_number() ? x.value<double>() : std::nullopt;
    if (!d) return false;
    p.values.push_back(float(*d));
    return true;
  };
  if (auto s = v.value_exact<std::string>()) {
    p.semantic = *s;
    return true;
  }
  if (const toml::array* a = v.as_array()) {
    for (const auto& x : *a) {
      bool ok = true;
      if (const toml::array* inner = x.as_array()) {
        for (const auto& y : *inner) ok = ok && number(y);
      } else {
        ok = number(x);
      }
      if (!ok) return L.Fail(x.source(), fmt::format("parameter '{}': values must be numbers", name));
    }
    if (p.values.empty()) return L.Fail(v.source(), fmt::format("parameter '{}' has no values", name));
    return true;
  }
  if (number(v)) return true;
  return L.Fail(v.source(), fmt::format("parameter '{}' must be a number, an array of numbers or a semantic name", name));
}

bool LoadTexture(Loader& L, const std::string& name, const toml::node& v, const std::string& baseDir, TextureDesc& d) {
  const toml::table* tt = v.as_table();
  if (!tt) return L.Fail(v.source(), fmt::format("[textures.{}] must be a table", name));
  const std::string table = "textures." + name;
  if (!L.Keys(*tt, table, {"file", "procedural", "size", "squares", "bumpiness", "color_a", "color_b", "min_filter",
                           "mag_filter", "mip_filter", "address_u", "address_v", "exponent"}))
    return false;
  d.name = name;
  d.where = L.Where(v.source());
  if (!L.String(*tt, "file", d.file) ||
      !L.Enum(*tt, "procedural", d.procedural, {"checker", "normalmap", "cube", "constant", "normalize_cube", "pow_lut", "gradient", "levels", "volume"}))
    return false;
  if (!d.file.empty() && !d.procedural.empty())
    return L.Fail(v.source(), fmt::format("[{}] has both 'file' and 'procedural'", table));
  if (d.file.empty() && d.procedural.empty()) d.procedural = "checker";
  if (!d.file.empty()) d.file = ResolvePath(baseDir, d.file);
  std::array<int, 2> size{d.width, d.height};
  if (!L.Ints2(*tt, "size", size, 1, kMaxTextureSide, fmt::format("two integers [W, H] from 1 to {}", kMaxTextureSide)))
    return false;
  d.width = size[0];
  d.height = size[1];
  if (!L.Int(*tt, "squares", d.squares, 1, 4096) || !L.Number(*tt, "bumpiness", d.bumpiness, false) ||
      !L.Numbers(*tt, "color_a", d.colorA, "[r, g, b, a]") || !L.Numbers(*tt, "color_b", d.colorB, "[r, g, b, a]") ||
      !L.Number(*tt, "exponent", d.exponent, false))
    return false;
  if (tt->get("exponent") && (d.procedural != "pow_lut" || d.exponent < 0 || d.exponent > 4096))
    return L.Fail(tt->get("exponent")->source(), d.procedural != "pow_lut"
                                                     ? std::string("'exponent' is a key of procedural = \"pow_lut\" only")
                                                     : std::string("'exponent' must be a number from 0 to 4096"));
  for (auto [key, out] : {std::pair{"min_filter", &d.minFilter}, {"mag_filter", &d.magFilter}})
    if (!L.Enum(*tt, key, *out, {"point", "linear"})) return false;
  if (!L.Enum(*tt, "mip_filter", d.mipFilter, {"point", "linear", "none"})) return false;
  for (auto [key, out] : {std::pair{"address_u", &d.addressU}, {"address_v", &d.addressV}})
    if (!L.Enum(*tt, key, *out, {"wrap", "clamp", "mirror"})) return false;
  return true;
}

// `defines` (top level and in [[variants]]): NAME = "value" | number | boolean, as /D NAME=value.
bool LoadDefines(Loader& L, const toml::table& t, std::vector<std::pair<std::string, std::string>>& out) {
  bool ok = true;
  if (const toml::table* dt = L.Table(t, "defines", ok)) {
    for (auto&& [k, d] : *dt) {
      std::string name(k.str()), value;
      bool identifier = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
      for (char c : name) identifier = identifier && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
      if (!identifier) return L.Fail(k.source(), fmt::format("define '{}' is not an identifier", name));
      if (auto str = d.value_exact<std::string>()) value = *str;
      else if (auto i = d.value_exact<int64_t>()) value = std::to_string(*i);
      else if (auto f = d.value_exact<double>(); f && std::isfinite(*f)) value = fmt::format("{}", *f);
      else if (auto b = d.value_exact<bool>()) value = *b ? "1" : "0";
      else return L.Fail(d.source(), fmt::format("define '{}' must be a string, a number or a boolean", name));
      out.push_back({name, value});
    }
  }
  return ok;
}

// A [[variants]] table of hlslc trade: name, effect, technique, [vs]/[ps], defines, precision, math.
bool LoadVariant(Loader& L, const toml::node& v, const std::string& baseDir, Variant& out) {
  const toml::table* vt = v.as_table();
  if (!vt) return L.Fail(v.source(), "'variants' must be an array of tables ([[variants]])");
  if (!L.Keys(*vt, "[variants]", {"name", "effect", "technique", "vs", "ps", "defines", "precision", "math"})) return false;
  out.where = L.Where(v.source());
  if (!L.String(*vt, "name", out.name) || !L.String(*vt, "effect", out.effect) || !L.String(*vt, "technique", out.technique))
    return false;
  if (out.name.empty()) return L.Fail(v.source(), "a [[variants]] table needs a 'name'");
  if (!out.effect.empty()) out.effect = ResolvePath(baseDir, out.effect);
  bool ok = true;
  for (const char* stage : {"vs", "ps"}) {
    const toml::table* st = L.Table(*vt, stage, ok);
    if (!ok) return false;
    if (!st) continue;
    ShaderSource& s = std::string(stage) == "vs" ? out.vs : out.ps;
    if (!L.Keys(*st, fmt::format("variants.{}", stage), {"file", "entry", "profile"}) || !L.String(*st, "file", s.file) ||
        !L.String(*st, "entry", s.entry) || !L.String(*st, "profile", s.profile))
      return false;
    if (s.file.empty()) return L.Fail(vt->get(stage)->source(), fmt::format("[variants.{}] needs 'file'", stage));
    s.file = ResolvePath(baseDir, s.file);
    if (s.entry.empty()) s.entry = "main";
    if (s.profile.empty()) s.profile = std::string(stage) == "vs" ? "vs_2_0" : "ps_2_0";
  }
  if (!out.vs.file.empty() && out.ps.file.empty())
    return L.Fail(vt->get("vs")->source(), fmt::format("variant '{}' has a [vs] but no [ps]", out.name));
  if (!out.ps.file.empty() && (!out.effect.empty() || !out.technique.empty()))
    return L.Fail(vt->get("ps")->source(), fmt::format("variant '{}' names both an effect/technique and [vs]/[ps] shaders", out.name));
  if (!LoadDefines(L, *vt, out.defines)) return false;
  std::string text;
  if (!L.String(*vt, "precision", text)) return false;
  if (vt->get("precision") && !(out.precision = vm::ParsePrecision(text)))
    return L.Fail(vt->get("precision")->source(),
                  fmt::format("'precision' must be one of \"fp32\", \"fp24\", \"fp16\", \"pp\", \"ref\" (got \"{}\")", text));
  text.clear();
  if (!L.String(*vt, "math", text)) return false;
  if (vt->get("math") && !(out.math = vm::ParseMathMode(text)))
    return L.Fail(vt->get("math")->source(), fmt::format("'math' must be one of \"exact\", \"d3d9\" (got \"{}\")", text));
  return true;
}

bool LoadVariants(Loader& L, const toml::table& t, Scene& sc) {
  if (const toml::node* n = t.get("variants")) {
    const toml::array* a = n->as_array();
    if (!a) return L.Fail(n->source(), "'variants' must be an array of tables ([[variants]])");
    for (const toml::node& v : *a) {
      Variant var;
      if (!LoadVariant(L, v, sc.baseDir, var)) return false;
      for (const Variant& other : sc.variants)
        if (other.name == var.name)
          return L.Fail(v.source(), fmt::format("variant name '{}' is used twice (first at {})", var.name, other.where));
      sc.variants.push_back(var);
    }
  }
  if (!L.String(t, "reference", sc.reference) || !LoadDefines(L, t, sc.defines)) return false;
  if (!sc.reference.empty()) {
    bool found = false;
    for (const Variant& v : sc.variants) found = found || v.name == sc.reference;
    if (!found) return L.Fail(t.get("reference")->source(), fmt::format("'reference' names no variant ('{}')", sc.reference));
  }
  return true;
}

// toml++ 3.3.0 reaches TOML_UNREACHABLE (undefined behaviour) when it tests certain non-ASCII code points for
// whitespace (marzer/tomlplusplus#295 and #190; found by tests/fuzz fuzz_scene): its generated
// is_non_ascii_horizontal_whitespace() has no case for most code points of five of its 0x3FA-wide blocks. The
// parser tests for whitespace in many places (after values, keys, line-ending backslashes), also on malformed
// input, so the only safe rule is: none of those code points reach it, wherever they are. They are rejected with
// their line; in a string they can be written as a \uXXXX escape, which toml++ decodes without the test.
bool UnsafeForToml(const std::string& text, const std::string& path, std::string& error) {
  auto affected = [](uint32_t c) {
    if (c < 0xA1 || c > 0xFEFE) return false;
    uint32_t block = (c - 0xA0) / 0x3FA;  // the generated function's child index
    if (block != 0 && block != 5 && block != 7 && block != 11 && block != 63) return false;
    bool space = c == 0x1680 || c == 0x180E || (c >= 0x2000 && c <= 0x200B) || (c >= 0x205F && c <= 0x2060) ||
                 c == 0x202F || c == 0x3000;
    return !space;
  };
  size_t line = 1;
  for (size_t i = 0; i < text.size();) {
    unsigned char b0 = static_cast<unsigned char>(text[i]);
    if (b0 == '\n') ++line;
    if (b0 < 0x80) {
      ++i;
      continue;
    }
    size_t len = b0 >= 0xF0 ? 4 : b0 >= 0xE0 ? 3 : b0 >= 0xC0 ? 2 : 1;
    uint32_t c = len == 1 ? 0 : b0 & (0x7Fu >> len);
    for (size_t k = 1; k < len; ++k)
      c = (c << 6) | (i + k < text.size() ? static_cast<unsigned char>(text[i + k]) & 0x3Fu : 0u);
    if (len > 1 && affected(c)) {
      error = fmt::format("{}({}): error: U+{:04X} is a character the TOML library (toml++ 3.3.0) mishandles; in a "
                          "string, write it as \\u{:04X}", path, line, c, c);
      return true;
    }
    i += len;  // malformed UTF-8 is toml++'s to report
  }
  return false;
}

}  // namespace

std::string ResolvePath(const std::string& baseDir, const std::string& p) {
  if (p.empty() || baseDir.empty() || std::filesystem::path(p).is_absolute()) return p;
  return (std::filesystem::path(baseDir) / p).lexically_normal().string();
}

bool LoadScene(const std::string& path, Scene& sc, std::string& error) {
  constexpr size_t kMaxSceneBytes = 16u << 20;
  std::error_code ec;
  auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxSceneBytes) {
    error = fmt::format("{}: error: the scene file is larger than the limit of {} MB", path, kMaxSceneBytes >> 20);
    return false;
  }
  auto text = ReadFile(path);
  if (!text) {
    error = fmt::format("{}: error: cannot read the scene file", path);
    return false;
  }
  if (UnsafeForToml(*text, path, error)) return false;
  auto parsed = toml::parse(*text, path);
  if (!parsed) {
    const auto& e = parsed.error();
    if (e.source().begin.line == 0)
      error = fmt::format("{}: error: {}", path, e.description());
    else
      error = fmt::format("{}({},{}): error: {}", path, e.source().begin.line, e.source().begin.column, e.description());
    return false;
  }
  Loader L{path, error};
  const toml::table& t = parsed.table();
  // A scene path without a directory component ("toon.toml") leaves baseDir empty: paths stay relative to the
  // working directory, never to "/".
  sc.baseDir = std::filesystem::path(path).parent_path().string();
  if (!L.Keys(t, "", {"effect", "technique", "vs", "ps", "size", "clear", "mesh", "camera", "params", "cull", "quad", "textures",
                  "precision", "math", "variants", "reference", "defines"}))
    return false;
  if (!L.String(t, "effect", sc.effect) || !L.String(t, "technique", sc.technique) || !L.Bool(t, "quad", sc.quad))
    return false;
  sc.effect = ResolvePath(sc.baseDir, sc.effect);
  bool ok = true;
  for (const char* stage : {"vs", "ps"}) {
    const toml::table* st = L.Table(t, stage, ok);
    if (!ok) return false;
    if (!st) continue;
    ShaderSource& s = std::string(stage) == "vs" ? sc.vs : sc.ps;
    if (!L.Keys(*st, stage, {"file", "entry", "profile"}) || !L.String(*st, "file", s.file) ||
        !L.String(*st, "entry", s.entry) || !L.String(*st, "profile", s.profile))
      return false;
    if (s.file.empty()) return L.Fail(t.get(stage)->source(), fmt::format("[{}] needs 'file'", stage));
    s.file = ResolvePath(sc.baseDir, s.file);
    if (s.entry.empty()) s.entry = "main";
    if (s.profile.empty()) s.profile = std::string(stage) == "vs" ? "vs_2_0" : "ps_2_0";
  }
  std::array<int, 2> size{sc.width, sc.height};
  if (!L.Ints2(t, "size", size, 1, kMaxImageSide,
               fmt::format("two positive integers [W, H] (each at most {})", kMaxImageSide)))
    return false;
  if (int64_t(size[0]) * size[1] > kMaxImagePixels)
    return L.Fail(t.get("size")->source(), fmt::format("'size' {}x{} is over the limit of {} pixels ({} Mpixel)", size[0],
                                                       size[1], kMaxImagePixels, kMaxImagePixels >> 20));
  sc.width = size[0];
  sc.height = size[1];
  if (!L.Numbers(t, "clear", sc.clear, "[r, g, b, a]")) return false;
  std::string cull;
  if (!L.Enum(t, "cull", cull, {"ccw", "cw", "none"})) return false;
  sc.cull = cull == "none" ? vm::Cull::None : cull == "cw" ? vm::Cull::CW : vm::Cull::CCW;
  // The numeric model (docs/vm.md "Precision models and numeric rules"); --precision/--math override it.
  std::string precision(vm::PrecisionName(sc.numerics.precision)), math(vm::MathModeName(sc.numerics.math));
  if (!L.Enum(t, "precision", precision, {"fp32", "fp24", "fp16", "pp", "ref"}) ||
      !L.Enum(t, "math", math, {"exact", "d3d9"}))
    return false;
  sc.numerics.precision = *vm::ParsePrecision(precision);
  sc.numerics.math = *vm::ParseMathMode(math);
  if (const toml::table* m = L.Table(t, "mesh", ok)) {
    if (!L.Keys(*m, "mesh", {"type", "segments", "radius", "size", "minor_radius", "file"}) ||
        !L.Enum(*m, "type", sc.meshKind, {"quad", "sphere", "plane", "cube", "torus", "obj"}) ||
        !L.Ints2(*m, "segments", sc.segments, 3, kMaxMeshVertices, "two integers [slices, stacks], each at least 3") ||
        !L.Number(*m, "radius", sc.radius, true) || !L.Number(*m, "size", sc.size, true) ||
        !L.Number(*m, "minor_radius", sc.minorRadius, true) || !L.String(*m, "file", sc.meshFile))
      return false;
    if (const toml::node* seg = m->get("segments")) {
      int64_t verts = int64_t(sc.segments[0] + 1) * (sc.segments[1] + 1);
      if (verts > kMaxMeshVertices)
        return L.Fail(seg->source(), fmt::format("'segments' [{}, {}] makes {} vertices, over the limit of {}",
                                                 sc.segments[0], sc.segments[1], verts, kMaxMeshVertices));
    }
    if (sc.meshKind == "obj" && sc.meshFile.empty()) return L.Fail(t.get("mesh")->source(), "mesh type \"obj\" needs 'file'");
    sc.meshFile = ResolvePath(sc.baseDir, sc.meshFile);
  }
  if (!ok) return false;
  if (const toml::table* c = L.Table(t, "camera", ok)) {
    if (!L.Keys(*c, "camera", {"eye", "target", "up", "fov", "near", "far"}) ||
        !L.Numbers(*c, "eye", sc.eye, "[x, y, z]") || !L.Numbers(*c, "target", sc.target, "[x, y, z]") ||
        !L.Numbers(*c, "up", sc.up, "[x, y, z]") || !L.Number(*c, "fov", sc.fovDegrees, true) ||
        !L.Number(*c, "near", sc.zNear, true) || !L.Number(*c, "far", sc.zFar, true))
      return false;
    if (sc.fovDegrees >= 180) return L.Fail(c->get("fov")->source(), "'fov' must be between 0 and 180 degrees");
    if (!(sc.zNear < sc.zFar)) return L.Fail(t.get("camera")->source(), "'near' must be less than 'far'");
  }
  if (!ok) return false;
  if (const toml::table* ps = L.Table(t, "params", ok)) {
    for (auto&& [k, v] : *ps) {
      Param p;
      p.name = std::string(k.str());
      p.where = L.Where(k.source());
      if (!ParamValues(L, v, p.name, p)) return false;
      sc.params.push_back(p);
    }
  }
  if (!ok) return false;
  if (const toml::table* tx = L.Table(t, "textures", ok)) {
    for (auto&& [k, v] : *tx) {
      TextureDesc d;
      if (!LoadTexture(L, std::string(k.str()), v, sc.baseDir, d)) return false;
      sc.textures.push_back(d);
    }
  }
  if (!ok) return false;
  if (!LoadVariants(L, t, sc)) return false;
  if (sc.effect.empty() && sc.ps.file.empty()) {
    error = fmt::format("{}: error: the scene names neither an effect nor a pixel shader ([ps] file = ...)", path);
    return false;
  }
  if (!sc.effect.empty() && (!sc.ps.file.empty() || !sc.vs.file.empty())) {
    error = fmt::format("{}: error: the scene names both an effect and [vs]/[ps] shaders", path);
    return false;
  }
  return true;
}

}  // namespace hlslc::scene

// The playground's controls from the effect's annotations, and the outline (functions, techniques) for the
// pickers. Both parse the source with the compiler's own preprocessor and parser; #include is refused.
#include <cctype>
#include <cstdlib>
#include <map>

#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/serve/serve.h"

namespace hlslc::serve {

namespace {

std::optional<ast::TranslationUnit> ParseSource(const std::string& source,
                                                const std::vector<std::pair<std::string, std::string>>& defines) {
  SourceManager sm;
  DiagEngine diags(sm);
  PreprocessOptions ppo;
  ppo.defines = defines;
  ppo.readFile = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  Preprocessor pp(sm, diags, ppo);
  std::vector<Token> tokens = pp.Run("playground.fx", source);
  if (diags.HasErrors()) return std::nullopt;
  ast::TranslationUnit unit = Parse(tokens, diags);
  return unit;  // with syntax errors too: the parser recovers, and the declarations it kept are still useful
}


std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A string literal's text without its quotes.
std::optional<std::string> StringValue(const ast::Expr& e) {
  if (e.kind != ast::ExprKind::StringLit) return std::nullopt;
  std::string s = e.op;
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::optional<double> NumberValue(const ast::Expr& e) {
  std::vector<double> v;
  if (!ast::FlattenLiterals(e, v) || v.size() != 1) return std::nullopt;
  return v[0];
}

// float, half3, int2, bool4 ... -> components; 0 for anything else (matrices, samplers, structs).
int Components(const std::string& type) {
  for (const char* base : {"float", "half", "double", "int", "uint", "bool"}) {
    std::string b = base;
    if (type.rfind(b, 0) != 0) continue;
    std::string rest = type.substr(b.size());
    if (rest.empty()) return 1;
    if (rest.size() == 1 && rest[0] >= '1' && rest[0] <= '4') return rest[0] - '0';
    return 0;
  }
  return 0;
}

}  // namespace

std::vector<Control> Controls(const std::string& source, const std::vector<std::pair<std::string, std::string>>& defines) {
  std::vector<Control> out;
  auto unit = ParseSource(source, defines);
  if (!unit) return out;
  for (const ast::VarDecl& v : unit->vars) {
    if ((v.mods & (ast::kStatic | ast::kConst)) || v.samplerState || !v.semantic.empty() || v.arraySize >= 0) continue;
    int n = Components(v.typeName);
    if (n == 0) continue;
    Control c;
    c.name = v.name;
    c.type = v.typeName;
    c.components = n;
    c.label = v.name;
    c.line = int(v.loc.line);
    std::vector<double> init;
    bool hasDefault = v.init && ast::FlattenLiterals(*v.init, init) && !init.empty();
    if (hasDefault && init.size() == 1) init.assign(size_t(n), init[0]);
    c.values = hasDefault && init.size() == size_t(n) ? init : std::vector<double>(size_t(n), 0.0);
    bool hasMin = false, hasMax = false, hidden = false;
    for (const ast::Annotation& a : v.annotations) {
      if (!a.value) continue;
      std::string key = Lower(a.name);
      if (key == "uiname" || key == "sasuilabel") {
        if (auto s = StringValue(*a.value)) c.label = *s;
      } else if (key == "uiwidget" || key == "sasuicontrol") {
        if (auto s = StringValue(*a.value)) {
          std::string w = Lower(*s);
          if (w == "slider") c.widget = "slider";
          else if (w == "color" || w == "colorpicker") c.widget = "color";
          else if (w == "none") hidden = true;
        }
      } else if (key == "uimin" || key == "sasuimin") {
        if (auto d = NumberValue(*a.value)) c.min = *d, hasMin = true;
      } else if (key == "uimax" || key == "sasuimax") {
        if (auto d = NumberValue(*a.value)) c.max = *d, hasMax = true;
      } else if (key == "uistep" || key == "sasuistep") {
        if (auto d = NumberValue(*a.value)) c.step = *d;
      }
    }
    if (hidden && hasDefault) continue;
    if (c.widget.empty()) c.widget = (hasMin || hasMax) ? "slider" : "number";
    if (c.widget == "color" && n < 3) c.widget = "slider";
    if (c.widget == "slider") {
      // A range that holds the default: [0, 1] unless the annotations or the default say otherwise.
      for (double x : c.values) {
        if (!hasMin && x < c.min) c.min = x;
        if (!hasMax && x > c.max) c.max = x;
      }
      if (c.max < c.min) std::swap(c.min, c.max);
    }
    if (c.widget == "color") c.min = 0, c.max = 1;
    if (v.typeName.rfind("int", 0) == 0 || v.typeName.rfind("uint", 0) == 0 || v.typeName.rfind("bool", 0) == 0)
      if (c.step == 0) c.step = 1;
    out.push_back(std::move(c));
  }
  return out;
}

Outline OutlineOf(const std::string& source, const std::vector<std::pair<std::string, std::string>>& defines) {
  Outline o;
  auto unit = ParseSource(source, defines);
  if (!unit) return o;
  std::map<std::string, bool> seen;
  for (const auto& f : unit->funcs)
    if (!seen[f.name]) {
      seen[f.name] = true;
      o.functions.push_back(f.name);
    }
  for (const auto& t : unit->techniques) o.techniques.push_back(t.name);
  for (const ast::VarDecl& v : unit->vars) {
    std::string t = Lower(v.typeName);
    if (t == "sampler" || t == "sampler2d" || t == "sampler1d" || t == "sampler3d") o.samplers.emplace_back(v.name, false);
    else if (t == "samplercube") o.samplers.emplace_back(v.name, true);
  }
  return o;
}

}  // namespace hlslc::serve

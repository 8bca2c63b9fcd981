#include "compiler/driver/driver.h"

#include <fmt/format.h>

#include <cctype>

#include "compiler/codegen/codegen.h"
#include "compiler/opt/pass.h"
#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/sema/sema.h"

namespace hlslc::driver {

namespace {

bool CompileOne(const ast::TranslationUnit& unit, const std::string& entry, const profiles::Profile& profile,
                const SourceLoc& requestLoc, const std::vector<ast::ExprPtr>* uniformArgs, const CompileOptions& opt,
                DiagEngine& diags, ShaderResult& out, std::string* trace) {
  sema::EntryRequest req;
  req.name = entry;
  req.stage = profile.stage;
  req.profile = profile.name;
  req.shaderMajor = profile.major;
  req.requestLoc = requestLoc;
  req.rowMajorDefault = opt.rowMajor;
  req.uniformArgs = uniformArgs;
  auto fn = sema::LowerEntry(unit, req, diags);
  if (!fn) return false;
  opt::PassContext ctx{profile, profile.Version()};
  std::string error;
  if (!opt::RunPipeline(*fn, ctx, opt.optLevel, trace, error)) {
    diags.Error(requestLoc, 8000, "internal compiler error: IR verification failed " + error);
    return false;
  }
  auto sel = codegen::Select(*fn, profile, diags);
  if (!sel) return false;
  SourceLoc where = fn->insts.empty() ? requestLoc : fn->insts.back().loc;
  if (!codegen::AllocateRegisters(*sel, profile, diags, where)) return false;
  codegen::Output o = codegen::Emit(*fn, *sel, profile, opt.commandLine, opt.partialPrecision);
  // Slot limits of the profile (the full per-profile checker reports every limit; this is the compiler's gate).
  if (profile.slots >= 0) {
    const isa::SlotCount& s = o.slots;
    bool split = profile.arithSlots > 0;
    if (split && s.arithmetic + s.flow > profile.arithSlots)
      diags.Error(where, 5608, fmt::format("Compiled shader code uses too many arithmetic instruction slots ({}). "
                                           "Max. allowed by the target ({}) is {}.", s.arithmetic + s.flow,
                                           profile.name, profile.arithSlots));
    if (split && s.texture > profile.texSlots)
      diags.Error(where, 5609, fmt::format("Compiled shader code uses too many texture instruction slots ({}). "
                                           "Max. allowed by the target ({}) is {}.", s.texture, profile.name,
                                           profile.texSlots));
    if (!split && s.Total() > profile.slots)
      diags.Error(where, 5608, fmt::format("Compiled shader code uses too many instruction slots ({}). "
                                           "Max. allowed by the target ({}) is {}.", s.Total(), profile.name,
                                           profile.slots));
    if (diags.HasErrors()) return false;
  }
  int maxConst = -1;
  for (const auto& b : sel->bindings)
    if (b.set == 'c') maxConst = std::max(maxConst, b.reg + b.count - 1);
  for (const auto& d : sel->defs) maxConst = std::max(maxConst, d.reg);
  if (maxConst >= profile.floatConsts) {
    diags.Error(where, 4559, fmt::format("compiled shader code uses too many constant registers ({}). Max. allowed by "
                                         "the target ({}) is {}.", maxConst + 1, profile.name, profile.floatConsts));
    return false;
  }
  out.profile = profile.name;
  out.entry = entry;
  out.listing = std::move(o.listing);
  out.tokens = std::move(o.tokens);
  out.slots = o.slots;
  out.temps = sel->tempsUsed;
  return true;
}

bool IEquals(const std::string& a, const char* b) {
  std::string x;
  for (char c : a) x += char(std::tolower(static_cast<unsigned char>(c)));
  return x == b;
}

}  // namespace

CompileResult Compile(const std::string& source, const CompileOptions& opt, SourceManager& sm, DiagEngine& diags) {
  CompileResult result;
  diags.SetWarningsAsErrors(opt.warningsAsErrors);
  PreprocessOptions ppo;
  ppo.includeDirs = opt.includeDirs;
  ppo.defines = opt.defines;
  ppo.readFile = opt.readFile;
  Preprocessor pp(sm, diags, ppo);
  std::vector<Token> tokens = pp.Run(opt.file, source);
  if (opt.preprocessOnly) {
    result.preprocessed = Preprocessor::ToText(tokens);
    result.ok = !diags.HasErrors();
    return result;
  }
  if (diags.HasErrors()) return result;
  ast::TranslationUnit unit = Parse(tokens, diags);
  if (diags.HasErrors()) return result;
  for (const ast::VarDecl& v : unit.vars) {
    if (!v.semantic.empty() && !(v.mods & ast::kStatic)) result.parameterSemantics.push_back({v.name, v.semantic});
    if (!v.samplerState) continue;
    CompileResult::SamplerInfo s;
    s.name = v.name;
    for (const ast::StateAssign& st : v.states) {
      if (st.isRef) s.texture = st.refName;
      else if (st.value && st.value->kind == ast::ExprKind::Ident) s.states.push_back({st.name, st.value->op});
    }
    result.samplers.push_back(std::move(s));
  }
  std::string* trace = opt.traceIr ? &result.irTrace : nullptr;
  SourceLoc none;
  if (opt.target.rfind("fx_", 0) == 0) {
    if (opt.target != "fx_2_0") {
      diags.Error(none, 9001, fmt::format("not supported by hlslc: effect profile '{}' (use fx_2_0)", opt.target));
      return result;
    }
    bool any = false;
    for (const ast::Technique& t : unit.techniques)
      for (const ast::Pass& p : t.passes)
        for (const ast::StateAssign& s : p.states) {
          if (!s.isCompile) continue;
          const profiles::Profile* prof = profiles::FindProfile(s.profile);
          bool vs = IEquals(s.name, "vertexshader"), ps = IEquals(s.name, "pixelshader");
          if (!prof) {
            diags.Error(s.profileLoc, 3000, fmt::format("syntax error: unexpected token '{}': not a shader profile", s.profile));
            continue;
          }
          if ((vs && prof->IsPixel()) || (ps && !prof->IsPixel())) {
            diags.Error(s.profileLoc, 3020, fmt::format("type mismatch: {} assigned a {} profile", s.name, s.profile));
            continue;
          }
          ShaderResult r;
          r.technique = t.name;
          r.pass = p.name;
          r.state = s.name;
          r.label = fmt::format("technique {}, pass {}, {}", t.name.empty() ? "<unnamed>" : t.name,
                                p.name.empty() ? "<unnamed>" : p.name, s.name);
          if (CompileOne(unit, s.func, *prof, s.funcLoc, &s.compileArgs, opt, diags, r, trace)) {
            result.shaders.push_back(std::move(r));
            any = true;
          }
        }
    if (!any && !diags.HasErrors())
      diags.Error(none, 9002, "the effect has no technique with a compiled shader (VertexShader = compile ...)");
    result.ok = !diags.HasErrors();
    return result;
  }
  const profiles::Profile* prof = profiles::FindProfile(opt.target);
  if (!prof) {
    diags.Error(none, 9003, fmt::format("unknown target profile '{}'", opt.target));
    return result;
  }
  ShaderResult r;
  if (CompileOne(unit, opt.entry, *prof, none, nullptr, opt, diags, r, trace)) result.shaders.push_back(std::move(r));
  result.ok = !diags.HasErrors();
  return result;
}

}  // namespace hlslc::driver

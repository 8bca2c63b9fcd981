#include "compiler/driver/driver.h"

#include <fmt/format.h>

#include <cctype>
#include <chrono>

#include "compiler/codegen/codegen.h"
#include "compiler/opt/pass.h"
#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/sema/sema.h"
#include "profiles/check.h"

namespace hlslc::driver {

namespace {

// Adds the time from its construction to `Lap` (or its end) to one StageTimes field; does nothing without one.
class StageClock {
 public:
  explicit StageClock(StageTimes* times) : times_(times) {
    if (times_) last_ = std::chrono::steady_clock::now();
  }
  void Lap(double StageTimes::*field) {
    if (!times_) return;
    auto now = std::chrono::steady_clock::now();
    times_->*field += std::chrono::duration<double, std::nano>(now - last_).count();
    last_ = now;
  }

 private:
  StageTimes* times_;
  std::chrono::steady_clock::time_point last_;
};

// Inputs marked ignoredUnlessRead (ir::Signature): dropped when no instruction reads them after the passes
// (the Input instructions are renumbered), X4502 where one still does.
bool DropIgnoredInputs(ir::Function& fn, const std::string& profile, DiagEngine& diags) {
  std::vector<uint8_t> read(fn.inputs.size(), 0);
  std::vector<uint8_t> isInput(fn.insts.size(), 0);
  for (size_t i = 0; i < fn.insts.size(); ++i)
    if (fn.insts[i].op == ir::Op::Input) isInput[i] = 1;
  for (const ir::Inst& in : fn.insts)
    for (ir::ValueId a : in.args)
      if (size_t(a) < fn.insts.size() && isInput[size_t(a)] && size_t(fn.insts[size_t(a)].param) < read.size())
        read[size_t(fn.insts[size_t(a)].param)] = 1;
  std::vector<int> remap(fn.inputs.size(), -1);
  std::vector<ir::Signature> kept;
  bool ok = true;
  for (size_t k = 0; k < fn.inputs.size(); ++k) {
    const ir::Signature& s = fn.inputs[k];
    if (s.ignoredUnlessRead && read[k]) {
      diags.Error(s.loc, 4502, fmt::format("invalid {} input semantic '{}{}'", profile, s.semantic, s.index ? std::to_string(s.index) : ""));
      ok = false;
    }
    if (s.ignoredUnlessRead) continue;
    remap[k] = int(kept.size());
    kept.push_back(s);
  }
  if (!ok || kept.size() == fn.inputs.size()) return ok;
  for (ir::Inst& in : fn.insts) {
    if (in.op != ir::Op::Input) continue;
    int to = size_t(in.param) < remap.size() ? remap[size_t(in.param)] : -1;
    if (to >= 0) {
      in.param = to;
    } else {  // the dropped input's own (unread) instruction
      in.op = ir::Op::Const;
      in.param = 0;
      in.f = {0, 0, 0, 0};
    }
  }
  fn.inputs = std::move(kept);
  return true;
}

bool CompileWith(const ast::TranslationUnit& unit, const std::string& entry, const profiles::Profile& profile,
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
  opt::Target target = opt::TargetFor(profile);
  // Code generation emits flow control for every profile that has it (TargetFor); which ifs and loops stay flow
  // control is the front end's choice, per statement (sema/flow_choice.cpp, docs/flow-control.md): /Gfa, fxc's
  // default or /Gfp, the attributes, and loops that cannot be unrolled.
  req.keepFlowControl = target.keepFlowControl;
  // /Od implies /Gfp (fxc's documentation; ../shared/reference/fxc-conventions.md); an explicit /Gfa wins.
  req.flowPolicy = opt.avoidFlowControl                                  ? sema::FlowPolicy::Avoid
                   : opt.preferFlowControl || opt.disableOptimizations ? sema::FlowPolicy::Prefer
                                                                         : sema::FlowPolicy::Default;
  req.dynamicFlow = target.dynamicFlow;
  req.unrollPass = opt.unrollPass;
  StageClock clock(opt.stageTimes);
  auto fn = sema::LowerEntry(unit, req, diags);
  clock.Lap(&StageTimes::sema);
  if (!fn) return false;
  opt::PassContext ctx{profile, profile.Version(), target};
  ctx.diags = &diags;  // a pass's located diagnostics (opt::Unroll's X3511)
  std::string error;
  int errorsBefore = diags.ErrorCount();
  if (!opt::RunPipeline(*fn, ctx, opt.optLevel, trace, error)) {
    diags.Error(requestLoc, 8000, "internal compiler error: IR verification failed " + error);
    return false;
  }
  if (diags.ErrorCount() != errorsBefore) return false;
  clock.Lap(&StageTimes::opt);
  if (!DropIgnoredInputs(*fn, profile.name, diags)) return false;
  // A profile without flow control (opt::Target::keepFlowControl off) gets straight-line IR (ir.h "Structure").
  if (!target.keepFlowControl && !ir::IsStraightLine(*fn)) {
    diags.Error(requestLoc, 8000, "internal compiler error: control flow left in the IR for a straight-line target");
    return false;
  }
  // UniformIndexed (a uniform array read at a run-time index) is code generation's: mova a0 / aL in vertex
  // shaders, X4511 in pixel shaders (codegen/flow.cpp).
  auto sel = codegen::Select(*fn, profile, diags);
  if (!sel) return false;
  SourceLoc where = fn->insts.empty() ? requestLoc : fn->insts.back().loc;
  codegen::AllocateRegisters(*sel);
  clock.Lap(&StageTimes::codegen);
  codegen::Output o = codegen::Emit(*fn, *sel, profile, opt.commandLine, opt.partialPrecision);
  clock.Lap(&StageTimes::emit);
  // The profile checker on the code before it is written: every violation, at the HLSL expression responsible.
  profiles::CheckResult check = profiles::Check(o.program, profile);
  for (const profiles::Violation& v : check.violations) {
    SourceLoc loc = v.instruction >= 0 && size_t(v.instruction) < o.locs.size() && o.locs[size_t(v.instruction)].Valid()
                        ? o.locs[size_t(v.instruction)]
                        : where;
    diags.Error(loc, v.code, v.message);
  }
  clock.Lap(&StageTimes::check);
  out.usage = check.usage;
  out.fits = check.Fits();
  out.profile = profile.name;
  out.entry = entry;
  out.listing = std::move(o.listing);
  out.tokens = std::move(o.tokens);
  out.slots = o.slots;
  out.temps = sel->tempsUsed;
  return out.fits;
}

bool CompileOne(const ast::TranslationUnit& unit, const std::string& entry, const profiles::Profile& profile,
                const SourceLoc& requestLoc, const std::vector<ast::ExprPtr>* uniformArgs, const CompileOptions& opt,
                DiagEngine& diags, ShaderResult& out, std::string* trace) {
  return CompileWith(unit, entry, profile, requestLoc, uniformArgs, opt, diags, out, trace);
}

// The profile a target name compiles for: /Gec upgrades ps_1_x to ps_2_0 as fxc's backwards-compatibility mode does.
const profiles::Profile* FindTarget(const CompileOptions& opt, const std::string& name) {
  std::string n = opt.upgradePs1x && name.rfind("ps_1_", 0) == 0 ? std::string("ps_2_0") : name;
  return opt.profileFor ? opt.profileFor(n) : profiles::FindProfile(n);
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
  if (opt.traceIncludes) ppo.includeTrace = &result.includeTrace;
  ppo.includedFiles = &result.includes;
  StageClock clock(opt.stageTimes);
  Preprocessor pp(sm, diags, ppo);
  std::vector<Token> tokens = pp.Run(opt.file, source);
  clock.Lap(&StageTimes::pp);
  if (opt.preprocessOnly) {
    result.preprocessed = Preprocessor::ToText(tokens, sm);
    result.ok = !diags.HasErrors();
    return result;
  }
  if (diags.HasErrors()) return result;
  ast::TranslationUnit unit = Parse(tokens, diags);
  clock.Lap(&StageTimes::parse);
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
          any = any || s.isAsm;  // an assembled shader (written by the effect writer) counts as one
          if (!s.isCompile) continue;
          const profiles::Profile* prof = FindTarget(opt, s.profile);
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
          bool ok = CompileOne(unit, s.func, *prof, s.funcLoc, &s.compileArgs, opt, diags, r, trace);
          if (ok || !r.listing.empty()) result.shaders.push_back(std::move(r));
          any = any || ok;
        }
    if (!any && !diags.HasErrors())
      diags.Error(none, 9002, "the effect has no technique with a compiled shader (VertexShader = compile ...)");
    result.ok = !diags.HasErrors();
    return result;
  }
  const profiles::Profile* prof = FindTarget(opt, opt.target);
  if (!prof) {
    diags.Error(none, 9003, fmt::format("unknown target profile '{}'", opt.target));
    return result;
  }
  ShaderResult r;
  const std::vector<ast::ExprPtr>* args = nullptr;
  if (opt.passState.size() == 3) {
    size_t t = size_t(opt.passState[0]), p = size_t(opt.passState[1]), s = size_t(opt.passState[2]);
    if (t < unit.techniques.size() && p < unit.techniques[t].passes.size() && s < unit.techniques[t].passes[p].states.size())
      args = &unit.techniques[t].passes[p].states[s].compileArgs;
  }
  bool ok = CompileOne(unit, opt.entry, *prof, none, args, opt, diags, r, trace);
  // A shader that compiled but does not fit its profile is kept (the fit report shows its counts).
  if (ok || !r.listing.empty()) result.shaders.push_back(std::move(r));
  result.ok = !diags.HasErrors();
  return result;
}

}  // namespace hlslc::driver

#include "compiler/driver/fit.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <deque>

#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"

namespace hlslc::driver {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// An argument of `compile vs_2_0 VS(2, Tint)` as written (identifiers and literals; anything else `...`), for
// the report's label.
std::string ArgText(const ast::Expr& e) {
  switch (e.kind) {
    case ast::ExprKind::Ident: return e.op;
    case ast::ExprKind::IntLit: return std::to_string(e.ival);
    case ast::ExprKind::BoolLit: return e.ival ? "true" : "false";
    case ast::ExprKind::FloatLit: return fmt::format("{}", e.fval);
    case ast::ExprKind::Unary:
      if (e.args.size() == 1 && e.op == "-") return "-" + ArgText(*e.args[0]);
      return "...";
    default: return "...";
  }
}

struct Target {
  std::string label, entry;
  isa::ShaderType stage;
  std::vector<int> passState;
  std::string args;  // technique, pass, state of a `compile` with uniform arguments (CompileOptions)
};

// The shaders an effect compiles (technique/pass order, each entry and stage once, but every `compile` that
// passes uniform arguments on its own: `VS(1, GlowColor)` and `VS(2, Tint)` are two shaders, each compiled with
// its arguments); `functions` gets the names of the functions the file defines.
std::vector<Target> EffectTargets(const std::string& source, const CompileOptions& opt,
                                  std::vector<std::string>& functions) {
  SourceManager sm;
  DiagEngine diags(sm);
  PreprocessOptions ppo{opt.includeDirs, opt.defines, opt.readFile};
  Preprocessor pp(sm, diags, ppo);
  auto tokens = pp.Run(opt.file, source);
  ast::TranslationUnit unit = Parse(tokens, diags);
  for (const ast::FuncDecl& f : unit.funcs) functions.push_back(f.name);
  std::vector<Target> out;
  for (size_t ti = 0; ti < unit.techniques.size(); ++ti) {
    const ast::Technique& t = unit.techniques[ti];
    for (size_t pi = 0; pi < t.passes.size(); ++pi) {
      const ast::Pass& p = t.passes[pi];
      for (size_t si = 0; si < p.states.size(); ++si) {
        const ast::StateAssign& s = p.states[si];
        if (!s.isCompile) continue;
        std::string n = Lower(s.name);
        if (n != "vertexshader" && n != "pixelshader") continue;
        isa::ShaderType stage = n == "vertexshader" ? isa::ShaderType::Vertex : isa::ShaderType::Pixel;
        bool seen = false;
        for (const Target& x : out) seen = seen || (x.entry == s.func && x.stage == stage && x.passState.empty());
        if (seen && s.compileArgs.empty()) continue;
        Target tg{fmt::format("technique {}, pass {}, {}", t.name.empty() ? "<unnamed>" : t.name,
                              p.name.empty() ? "<unnamed>" : p.name, s.name),
                  s.func, stage, {}, {}};
        if (!s.compileArgs.empty()) {
          tg.passState = {int(ti), int(pi), int(si)};
          std::vector<std::string> args;
          for (const auto& a : s.compileArgs) args.push_back(ArgText(*a));
          tg.args = fmt::format("({})", fmt::join(args, ", "));
        }
        out.push_back(std::move(tg));
      }
    }
  }
  return out;
}

// A report row from one compile: fits, counts, the first error and how many there are.
void FillRow(const CompileResult& r, const DiagEngine& diags, FitRow& row) {
  row.fits = r.ok;
  row.compiled = !r.shaders.empty();
  if (row.compiled) row.usage = r.shaders[0].usage;
  for (const Diagnostic& d : diags.All()) {
    if (d.severity != Severity::Error) continue;
    ++row.errors;
    if (row.reason.empty()) {
      row.reason = diags.Format(d, DiagFormat::Fxc, false);
      row.reasonCode = d.code;
    }
  }
}

// `row` (when given) receives the compile as a report row: the row of that profile is the same compile, so
// the file is not compiled twice for it (each compile preprocesses and parses the whole file again).
bool SemanticsFit(const std::string& source, CompileOptions opt, const std::string& profile, FitRow* row) {
  opt.target = profile;
  SourceManager sm;
  DiagEngine diags(sm);
  CompileResult r = Compile(source, opt, sm, diags);
  if (row) {
    row->profile = profile;
    FillRow(r, diags, *row);
  }
  for (const Diagnostic& d : diags.All())
    if (d.severity == Severity::Error && (d.code == 4502 || d.code == 3502 || d.code == 3503)) return false;
  // A vertex shader writes a position: an entry whose semantics fit vs_3_0 but that outputs no POSITION is a
  // pixel shader (float4 main(float2 uv : TEXCOORD0) : COLOR reads well as either).
  if (profile.rfind("vs_", 0) == 0 && !r.shaders.empty()) {
    isa::DecodeError de;
    auto prog = isa::Decode(r.shaders[0].tokens, de);
    if (!prog) return true;
    for (const isa::Instruction& in : prog->code)
      if (in.op == isa::Opcode::Dcl && in.dst.type == isa::RegType::Output && in.usage == isa::DclUsage::Position)
        return true;
    return false;
  }
  return true;
}

}  // namespace

std::vector<FitEntry> Fit(const std::string& source, const FitOptions& fo, std::string& error) {
  std::vector<Target> targets;
  std::vector<FitRow> compiled;  // rows SemanticsFit already compiled (plain HLSL, no caps)
  std::vector<std::string> functions;
  std::vector<Target> effect = EffectTargets(source, fo.compile, functions);
  auto defined = [&](const std::string& name) {
    return std::find(functions.begin(), functions.end(), name) != functions.end();
  };
  std::string entry = fo.entry;
  // A plain HLSL file without techniques: its `main`, as for compiling.
  if (entry.empty() && effect.empty() && defined("main")) entry = "main";
  if (!entry.empty() && !defined(entry)) {
    error = fmt::format("error X3501: '{}': entrypoint not found", entry);
    return {};
  }
  if (entry.empty()) {
    targets = effect;
    if (targets.empty()) {
      error = "error X3501: the file has no technique with a compiled shader and no 'main'; name the entry point with -E";
      return {};
    }
  } else {
    std::vector<isa::ShaderType> stages;
    if (fo.stage) {
      stages.push_back(*fo.stage);
    } else {
      CompileOptions o = fo.compile;
      o.entry = entry;
      // Without caps (and a caller's profile lookup) these compiles are exactly the vs_3_0 / ps_3_0 rows.
      const bool reuse = !fo.caps && !fo.compile.profileFor;
      FitRow vs, ps;
      if (SemanticsFit(source, o, "vs_3_0", reuse ? &vs : nullptr)) stages.push_back(isa::ShaderType::Vertex);
      if (SemanticsFit(source, o, "ps_3_0", reuse ? &ps : nullptr)) stages.push_back(isa::ShaderType::Pixel);
      if (reuse) compiled = {vs, ps};
      if (stages.empty()) {
        stages.push_back(isa::ShaderType::Vertex);
        stages.push_back(isa::ShaderType::Pixel);
      }
    }
    for (auto st : stages)
      targets.push_back({st == isa::ShaderType::Vertex ? "vertex shader" : "pixel shader", entry, st, {}, {}});
  }
  // Profiles as the device sees them (caps), kept alive for the rows.
  std::deque<profiles::Profile> view;
  for (const profiles::Profile& p : profiles::AllProfiles()) {
    if (fo.caps) {
      auto applied = profiles::ApplyCaps(p, *fo.caps);
      if (applied) {
        view.push_back(*applied);
        continue;
      }
      profiles::Profile unsupported = p;
      unsupported.slots = -2;  // marker: the card does not run it
      view.push_back(unsupported);
      continue;
    }
    view.push_back(p);
  }
  std::vector<FitEntry> out;
  for (const Target& t : targets) {
    FitEntry e;
    e.label = t.label;
    e.args = t.args;
    e.entry = t.entry;
    e.stage = t.stage;
    for (const profiles::Profile& p : view) {
      if (p.stage != t.stage) continue;
      FitRow row;
      row.profile = p.name;
      row.limits = p;
      if (p.slots == -2) {
        row.supported = false;
        row.reason = fmt::format("{} does not support {}", fo.caps ? fo.caps->name : "the device", p.name);
        e.rows.push_back(row);
        continue;
      }
      auto done = std::find_if(compiled.begin(), compiled.end(), [&](const FitRow& c) { return c.profile == p.name; });
      if (done != compiled.end()) {
        FitRow reused = *done;
        reused.limits = p;
        e.rows.push_back(reused);
        if (reused.fits && e.lowest.empty() && p.slots >= 0) e.lowest = p.name;
        continue;
      }
      CompileOptions o = fo.compile;
      o.target = p.name;
      o.entry = t.entry;
      o.passState = t.passState;
      o.profileFor = [&view](const std::string& name) -> const profiles::Profile* {
        for (const profiles::Profile& q : view)
          if (q.name == name) return &q;
        return nullptr;
      };
      SourceManager sm;
      DiagEngine diags(sm);
      CompileResult r = Compile(source, o, sm, diags);
      FillRow(r, diags, row);
      e.rows.push_back(row);
      if (row.fits && e.lowest.empty() && p.slots >= 0) e.lowest = p.name;
    }
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

std::string Limit(int v) { return v < 0 ? "unlimited" : std::to_string(v); }

}  // namespace

std::string FormatFit(const std::string& file, const std::vector<FitEntry>& entries, const profiles::Caps* caps, bool json) {
  if (json) {
    // nlohmann-json (ordered: the keys keep this order); invalid UTF-8 in a name is replaced, never thrown.
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const FitEntry& e : entries) {
      nlohmann::ordered_json entry;
      entry["file"] = file;
      entry["shader"] = e.label;
      entry["entry"] = e.entry;
      if (!e.args.empty()) entry["arguments"] = e.args;
      entry["stage"] = e.stage == isa::ShaderType::Pixel ? "pixel" : "vertex";
      entry["lowest"] = e.lowest.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(e.lowest);
      nlohmann::ordered_json rows = nlohmann::ordered_json::array();
      for (const FitRow& r : e.rows) {
        const profiles::Profile& p = r.limits;
        auto used = [&](int v) { return r.compiled ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
        nlohmann::ordered_json row;
        row["profile"] = r.profile;
        row["supported"] = r.supported;
        row["fits"] = r.fits;
        row["slots"] = used(r.usage.Total());
        row["slotLimit"] = p.slots;
        row["arithmetic"] = used(r.usage.arithmetic + r.usage.flow);
        row["arithmeticLimit"] = p.arithSlots;
        row["texture"] = used(r.usage.texture);
        row["textureLimit"] = p.texSlots;
        row["temps"] = used(r.usage.temps);
        row["tempLimit"] = p.temps;
        row["constants"] = used(r.usage.floatConsts);
        row["constantLimit"] = p.floatConsts;
        // flow-control nesting against the profile data (profiles.def; -1 = no limit but the static flow count)
        profiles::FlowLimits fl = profiles::FlowLimitsOf(p);
        row["loopDepth"] = used(r.usage.loopDepth);
        row["loopDepthLimit"] = fl.loopDepth;
        row["staticIfDepth"] = used(r.usage.staticIfDepth);
        row["staticIfDepthLimit"] = fl.staticIfDepth;
        row["dynamicDepth"] = used(r.usage.dynamicDepth);
        row["dynamicDepthLimit"] = fl.dynamicDepth;
        row["staticFlowCount"] = used(r.usage.staticFlowCount);
        row["staticFlowCountLimit"] = fl.staticFlowCount;
        // dependent texture reads (ps_2_x/ps_3_0; 0 = none, 1 = first order; limit -1 = none)
        row["dependentReadOrder"] = used(std::max(0, r.usage.dependentReadOrder));
        row["dependentReadOrderLimit"] = p.dependentReadOrder;
        row["errors"] = r.errors;
        row["reason"] = r.reason.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.reason);
        rows.push_back(std::move(row));
      }
      entry["profiles"] = std::move(rows);
      list.push_back(std::move(entry));
    }
    return list.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  }
  std::string s;
  for (const FitEntry& e : entries) {
    s += fmt::format("{}: {}{}{}\n", file, e.label, e.label == e.entry ? "" : ": " + e.entry + e.args,
                     caps ? fmt::format(" (on {})", caps->name) : "");
    s += fmt::format("  {:<8} {:<4} {:<14} {:<12} {:<10} {:<7} {:<9} {}\n", "profile", "fits", "slots", "arithmetic",
                     "texture", "temps", "constants", "first reason");
    for (const FitRow& r : e.rows) {
      const profiles::Profile& p = r.limits;
      auto used = [&](int v) { return r.compiled ? std::to_string(v) : std::string("-"); };
      std::string slots = fmt::format("{}/{}", used(r.usage.Total()), Limit(p.slots));
      std::string arith = p.arithSlots > 0 ? fmt::format("{}/{}", used(r.usage.arithmetic + r.usage.flow), p.arithSlots) : "";
      std::string tex = p.texSlots > 0 ? fmt::format("{}/{}", used(r.usage.texture), p.texSlots) : "";
      if (p.phases == 2) arith += "/phase";
      std::string reason = r.reason;
      if (r.errors > 1) reason += fmt::format(" (+{} more)", r.errors - 1);
      s += fmt::format("  {:<8} {:<4} {:<14} {:<12} {:<10} {:<7} {:<9} {}\n", r.profile,
                       !r.supported ? "n/a" : r.fits ? "yes" : "no", r.supported ? slots : "",
                       r.supported ? arith : "", r.supported ? tex : "", r.supported ? fmt::format("{}/{}", used(r.usage.temps), p.temps) : "",
                       r.supported ? fmt::format("{}/{}", used(r.usage.floatConsts), p.floatConsts) : "", reason);
    }
    // Flow-control nesting (used/limit from profiles.def), for the rows whose code has flow control.
    for (const FitRow& r : e.rows) {
      const profiles::Usage& u = r.usage;
      if (!r.compiled || !r.supported || u.loopDepth + u.staticIfDepth + u.dynamicDepth + u.staticFlowCount == 0) continue;
      profiles::FlowLimits fl = profiles::FlowLimitsOf(r.limits);
      s += fmt::format("  {:<8} flow control: loops {}/{}, if b# {}/{}, dynamic {}/{}, static flow instructions {}/{}\n", r.profile,
                       u.loopDepth, fl.loopDepth, u.staticIfDepth, Limit(fl.staticIfDepth), u.dynamicDepth, fl.dynamicDepth,
                       u.staticFlowCount, Limit(fl.staticFlowCount));
    }
    // Dependent texture reads (order: 1 = the coordinate was computed, 2 = it came from a texture read, ...).
    for (const FitRow& r : e.rows) {
      if (!r.compiled || !r.supported || r.usage.dependentReadOrder < 1 || r.limits.dependentReadOrder < 0) continue;
      s += fmt::format("  {:<8} dependent texture reads: order {}/{}\n", r.profile, r.usage.dependentReadOrder,
                       r.limits.dependentReadOrder);
    }
    s += fmt::format("  lowest profile that fits: {}\n\n", e.lowest.empty() ? "none" : e.lowest);
  }
  return s;
}

std::string FormatProfiles(const profiles::Caps* caps, bool json, bool sources) {
  std::string s;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  if (!json) {
    if (caps) s += fmt::format("Profiles on {} ({})\n\n", caps->name, caps->source);
    s += fmt::format("{:<8} {:<30} {:<10} {:<6} {:<8} {}\n", "Version", "Inst. Slots", "Constants", "Temps", "Samplers", "Notes");
    s += fmt::format("{:<8} {:<30} {:<10} {:<6} {:<8} {}\n", "=======", "===========", "=========", "=====", "========", "=====");
  }
  for (const profiles::Profile& base : profiles::AllProfiles()) {
    profiles::Profile p = base;
    bool supported = true;
    if (caps) {
      auto a = profiles::ApplyCaps(base, *caps);
      supported = a.has_value();
      if (a) p = *a;
    }
    std::string slots = p.slots < 0 ? "unlimited"
                        : p.phases == 2 ? fmt::format("{} ({}+{} per phase, 2 phases)", p.slots, p.arithSlots, p.texSlots)
                        : p.arithSlots > 0 ? fmt::format("{} ({} arith + {} tex)", p.slots, p.arithSlots, p.texSlots)
                                           : std::to_string(p.slots);
    std::vector<std::string> noteList;
    if (p.arbitrarySwizzle && p.IsPixel()) noteList.push_back("arbitrary swizzle");
    if (p.predication) noteList.push_back("predication");
    if (p.flow == 1) noteList.push_back("static flow control");
    if (p.flow == 2) noteList.push_back("dynamic flow control");
    if (p.gradients) noteList.push_back("gradients");
    if (p.tempRange) noteList.push_back(fmt::format("fixed point (r# +-{}, c# +-{})", p.tempRange, p.constRange));
    if (!supported) noteList = {"not supported by the device"};
    std::string notes = fmt::format("{}", fmt::join(noteList, ", "));
    if (json) {
      nlohmann::ordered_json row;
      row["profile"] = p.name;
      row["supported"] = supported;
      for (auto& [field, value] : profiles::Fields(base)) {
        int v = value;
        // report the device's values for the fields caps change
        if (field == "slots") v = p.slots;
        else if (field == "temps") v = p.temps;
        else if (field == "floatConsts") v = p.floatConsts;
        row[std::string(field)] = v;
      }
      list.push_back(std::move(row));
      continue;
    }
    s += fmt::format("{:<8} {:<30} {:<10} {:<6} {:<8} {}\n", p.name, slots, p.floatConsts, p.temps, p.samplers, notes);
    if (sources)
      for (auto& [field, value] : profiles::Fields(base))
        s += fmt::format("           {:<20} {:<6} {}\n", field, value, profiles::Source(base.name, field));
  }
  if (json) return list.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  return s;
}

}  // namespace hlslc::driver

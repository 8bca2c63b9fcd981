// hlslc_accuracy: sweeps the VM's arithmetic instructions over sampled and special inputs and measures each
// result against MPFR (docs/accuracy.md). Modes: markdown tables (default), --json, --check (asserts the bounds
// of bounds.cpp and the special-value rules of docs/vm.md; exits 1 naming what failed), --update-doc FILE
// (rewrites the generated section of docs/accuracy.md).
#include <nlohmann/json.hpp>

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "accuracy.h"
#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"

namespace hlslc::accuracy {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- running programs on the VM ----------------------------------------------------------------------------

struct Runner {
  std::optional<vm::Program> program;
  std::string error;
};

std::string Header(bool vertex) {
  return vertex ? "vs_3_0\ndcl_position v0\ndcl_texcoord0 v1\ndcl_texcoord1 v2\ndcl_position o0\n"
                : "ps_3_0\ndcl_texcoord0 v0\ndcl_texcoord1 v1\ndcl_texcoord2 v2\n";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

std::string ProgramText(const Op& op, const Model& m) {
  std::string pp = m.pp && !op.vertex ? "_pp" : "";
  std::string body;
  if (op.scalar) {
    for (const char* c : {"x", "y", "z", "w"}) body += Replace(Replace(op.text, "{c}", c), "{pp}", pp) + "\n";
  } else {
    body = Replace(op.text, "{pp}", pp) + "\n";
  }
  return Header(op.vertex) + body + (op.vertex ? "mov o0, r0\n" : "mov oC0, r0\n");
}

std::optional<vm::Program> Build(const std::string& text, std::string& error) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  if (!prog) {
    error = fmt::format("line {}: {}", ae.line, ae.message);
    return std::nullopt;
  }
  auto tokens = isa::Encode(*prog);
  return vm::Load(tokens, error);
}

// Selects the model on a machine (vm::Machine::SetNumerics; it applies to ps_2_0+ and leaves vertex shaders fp32).
void Configure(vm::Machine& machine, const Model& m) { machine.SetNumerics(m.numerics); }

// Runs `text` once with lane 0's inputs v0..v2 = `in` and returns r0 of lane 0.
std::optional<Vec4> RunOnce(const std::string& text, const Model& m, const Inputs& in, std::string& error) {
  auto p = Build(text, error);
  if (!p) return std::nullopt;
  vm::Machine machine(*p);
  Configure(machine, m);
  for (int s = 0; s < 3; ++s)
    for (int c = 0; c < 4; ++c) machine.Reg(vm::File::Input, s)[size_t(c)][0] = float(in[size_t(s)][size_t(c)]);
  if (machine.Run() != vm::ExecStatus::Ok) {
    error = "the program did not run to its end";
    return std::nullopt;
  }
  Vec4 r;
  for (int c = 0; c < 4; ++c) r[size_t(c)] = machine.Reg(vm::File::Temp, 0)[size_t(c)][0];
  return r;
}

// ---- measuring -------------------------------------------------------------------------------------------

struct Stats {
  long samples = 0;  // measured results (components)
  long skipped = 0;  // terms-unit results whose terms overflow the format (an unfused intermediate overflow)
  double maxUlp = 0, sumUlp = 0, maxAbs = 0;
  Inputs worst{};
  double worstVm = 0, worstExact = 0;
  int worstComp = 0;
};

uint64_t Seed(uint64_t seed, const std::string& a, const std::string& b, const char* c) {
  uint64_t h = 1469598103934665603ull ^ seed;  // FNV-1a
  for (const std::string& s : {a, b, std::string(c)})
    for (char ch : s + '\0') h = (h ^ uint8_t(ch)) * 1099511628211ull;
  return h;
}

std::optional<Stats> Measure(const Op& op, const Domain& d, const Model& m, long count, uint64_t seed, std::string& error) {
  auto p = Build(ProgramText(op, m), error);
  if (!p) {
    error = op.name + ": " + error;
    return std::nullopt;
  }
  vm::Machine machine(*p);
  Configure(machine, m);
  const Format& f = ResultFormat(m, op.vertex);
  Rng rng(Seed(seed, op.name, d.name, f.name));  // the same inputs for every math mode of a format
  const int perRun = op.perComponent ? 4 * vm::kLanes : vm::kLanes;
  Stats st;
  std::vector<Inputs> batch(static_cast<size_t>(perRun));
  std::array<Big, 4> exact, terms;
  for (long done = 0; done < count; done += perRun) {
    machine.Reset();
    for (int k = 0; k < perRun; ++k) {
      Inputs& in = batch[size_t(k)];
      in = Inputs{};
      d.draw(rng, f, in);
      for (int s = 0; s < op.nsrc; ++s) {
        vm::Vec& v = machine.Reg(vm::File::Input, s);
        if (op.perComponent) v[size_t(k % 4)][size_t(k / 4)] = float(in[size_t(s)][0]);
        else
          for (int c = 0; c < 4; ++c) v[size_t(c)][size_t(k)] = float(in[size_t(s)][size_t(c)]);
      }
    }
    if (machine.Run() != vm::ExecStatus::Ok) {
      error = op.name + ": the program did not run to its end";
      return std::nullopt;
    }
    const vm::Vec& r0 = machine.Reg(vm::File::Temp, 0);
    for (int k = 0; k < perRun && done + k < count; ++k) {
      const Inputs& in = batch[size_t(k)];
      op.exact(in, exact);
      if (op.unit == Unit::Terms) op.terms(in, terms);
      for (int c = 0; c < 4; ++c) {
        if (op.perComponent ? c > 0 : !(op.compare & (1 << c))) continue;
        double v = op.perComponent ? r0[size_t(k % 4)][size_t(k / 4)] : r0[size_t(c)][size_t(k)];
        const mpfr_t& t = exact[size_t(c)].v;
        const mpfr_t& unit = op.unit == Unit::Terms ? terms[size_t(c)].v : t;
        if (op.unit == Unit::Terms && std::fabs(RoundTo(unit, f)) >= MaxFinite(f)) {
          ++st.skipped;
          continue;
        }
        double e = UlpError(v, t, unit, f);
        Big diff(v);
        mpfr_sub(diff.v, diff.v, t, MPFR_RNDN);
        double abs = std::isfinite(v) && mpfr_number_p(t) ? std::fabs(mpfr_get_d(diff.v, MPFR_RNDU)) : (e == 0 ? 0 : kInf);
        ++st.samples;
        st.sumUlp += e;
        st.maxAbs = std::max(st.maxAbs, abs);
        if (e > st.maxUlp || (st.samples == 1)) {
          st.maxUlp = std::max(st.maxUlp, e);
          st.worst = in;
          st.worstVm = v;
          st.worstExact = mpfr_get_d(t, MPFR_RNDN);
          st.worstComp = c;
        }
      }
    }
  }
  return st;
}

// ---- special values (docs/vm.md, "Numeric policy") --------------------------------------------------------

struct Special {
  std::string name;    // as printed
  std::string text;    // the instruction(s); the result is r0
  bool vertex;
  Inputs in;
  int comp;            // the component checked
  double expected;
  std::string rule;
  double tolerance = 0;  // ULPs allowed, for results that are not exact by definition
  bool belowOne = false;  // frc: the expected value is also at most the format's largest value below 1
  // A known deviation of the VM in formats narrower than fp32 (reported in the table, not a check failure).
  std::string knownNarrow;
};

Vec4 All(double x) { return {x, x, x, x}; }

std::vector<Special> Specials() {
  const double inf = kInf, nan = kNaN, fmax = FLT_MAX;
  auto one = [](std::string name, std::string text, double a, double expected, std::string rule, bool vertex = false) {
    return Special{std::move(name), std::move(text), vertex, Inputs{All(a), All(0), All(0)}, 0, expected, std::move(rule)};
  };
  auto two = [](std::string name, std::string text, double a, double b, double expected, std::string rule) {
    return Special{std::move(name), std::move(text), false, Inputs{All(a), All(b), All(0)}, 0, expected, std::move(rule)};
  };
  std::vector<Special> s = {
      one("rcp(+0)", "rcp r0, v0.x", 0.0, fmax, "rcp(0) = +FLT_MAX"),
      one("rcp(-0)", "rcp r0, v0.x", -0.0, fmax, "rcp(0) = +FLT_MAX"),
      one("rcp(1)", "rcp r0, v0.x", 1.0, 1.0, "rcp(1) = 1 exactly"),
      one("rcp(+inf)", "rcp r0, v0.x", inf, 0.0, "IEEE 1/inf"),
      one("rcp(NaN)", "rcp r0, v0.x", nan, nan, "IEEE: NaN"),
      one("rsq(+0)", "rsq r0, v0.x", 0.0, fmax, "rsq(0) = +FLT_MAX"),
      one("rsq(-0)", "rsq r0, v0.x", -0.0, fmax, "rsq(0) = +FLT_MAX"),
      one("rsq(1)", "rsq r0, v0.x", 1.0, 1.0, "rsq(1) = 1 exactly"),
      one("rsq(-4)", "rsq r0, v0.x", -4.0, 0.5, "rsq(x) = 1/sqrt(|x|)"),
      one("rsq(+inf)", "rsq r0, v0.x", inf, 0.0, "IEEE 1/sqrt(inf)"),
      one("log(+0)", "log r0, v0.x", 0.0, -fmax, "log(0) = -FLT_MAX"),
      one("log(-0)", "log r0, v0.x", -0.0, -fmax, "log(0) = -FLT_MAX"),
      one("log(-8)", "log r0, v0.x", -8.0, 3.0, "log(x) = log2(|x|)"),
      one("log(+inf)", "log r0, v0.x", inf, inf, "IEEE log2(inf)"),
      one("log(NaN)", "log r0, v0.x", nan, nan, "IEEE: NaN"),
      one("exp(200)", "exp r0, v0.x", 200.0, 0x1p200, "exp overflow: the format's (+inf; fp24 saturates)"),
      one("exp(-200)", "exp r0, v0.x", -200.0, 0.0, "IEEE underflow: +0"),
      one("exp(-inf)", "exp r0, v0.x", -inf, 0.0, "IEEE exp2(-inf)"),
      two("pow(0, 0)", "pow r0, v0.x, v1.x", 0.0, 0.0, 1.0, "pow = |x|^y; 0^0 = 1 (C pow)"),
      two("pow(-2, 3)", "pow r0, v0.x, v1.x", -2.0, 3.0, 8.0, "pow(x, y) = |x|^y"),
      two("pow(0, -1)", "pow r0, v0.x, v1.x", 0.0, -1.0, inf, "pow = |x|^y; 0^-1 = +inf (C pow)"),
      two("mul(0, inf)", "mul r0, v0, v1", 0.0, inf, nan, "IEEE: 0 * inf = NaN"),
      Special{"mad(0, inf, 1)", "mad r0, v0, v1, v2", false, Inputs{All(0), All(inf), All(1)}, 0, nan, "IEEE: 0 * inf = NaN"},
      Special{"dp3((0,1,1), (inf,1,1))", "dp3 r0, v0, v1", false, Inputs{Vec4{0, 1, 1, 0}, Vec4{inf, 1, 1, 0}, All(0)}, 0, nan,
              "IEEE: 0 * inf = NaN"},
      two("add(inf, -inf)", "add r0, v0, v1", inf, -inf, nan, "IEEE: inf - inf = NaN"),
      two("add(FLT_MAX, FLT_MAX)", "add r0, v0, v1", fmax, fmax, inf, "IEEE overflow: +inf"),
      one("frc(-1e-9)", "frc r0, v0", -1e-9, 0x1.fffffep-1, "frc in [0, 1): the largest float below 1"),
      one("frc(-0)", "frc r0, v0", -0.0, 0.0, "x - floor(x) = +0"),
      Special{"frc(-2^-20)", "frc r0, v0", false, Inputs{All(-0x1p-20), All(0), All(0)}, 0, 1 - 0x1p-20,
              "frc in [0, 1): 1 - 2^-20, at most the largest value below 1", 0, true, ""},
      one("frc(+inf)", "frc r0, v0", inf, nan, "x - floor(x) = NaN"),
      two("min(NaN, 1)", "min r0, v0, v1", nan, 1.0, 1.0, "min/max with a NaN: src1"),
      two("min(1, NaN)", "min r0, v0, v1", 1.0, nan, nan, "min/max with a NaN: src1"),
      two("max(NaN, 1)", "max r0, v0, v1", nan, 1.0, 1.0, "min/max with a NaN: src1"),
      two("max(1, NaN)", "max r0, v0, v1", 1.0, nan, nan, "min/max with a NaN: src1"),
      Special{"cmp(-0, 1, 2)", "cmp r0, v0, v1, v2", false, Inputs{All(-0.0), All(1), All(2)}, 0, 1.0, "cmp: src0 >= 0 (-0 >= 0)"},
      Special{"cmp(NaN, 1, 2)", "cmp r0, v0, v1, v2", false, Inputs{All(nan), All(1), All(2)}, 0, 2.0, "cmp: src0 >= 0 (false for NaN)"},
      one("mov_sat(NaN)", "mov_sat r0, v0", nan, 0.0, "_sat of NaN = 0"),
      one("sincos(inf).x", "sincos r0.xy, v0.x", inf, nan, "IEEE cos(inf) = NaN"),
  };
  for (int c = 0; c < 4; ++c)
    s.push_back(Special{fmt::format("nrm(0, 0, 0, 0).{}", "xyzw"[c]), "nrm r0, v0", false, Inputs{All(0), All(0), All(0)}, c, 0.0,
                        "nrm of a zero vector = 0"});
  for (double scale : {1e-23, 1e30})
    for (int c = 0; c < 2; ++c)
      s.push_back(Special{fmt::format("nrm({:g}, {:g}, 0).{}", 3 * scale, 4 * scale, "xy"[c]), "nrm r0, v0", false,
                          Inputs{Vec4{3 * scale, 4 * scale, 0, 0}, All(0), All(0)}, c, c == 0 ? 0.6 : 0.8,
                          "nrm scales under-/overflowing vectors: the unit vector", 4.5});
  for (Special& x : s)  // the inputs as the VM holds them: floats
    for (Vec4& v : x.in)
      for (double& d : v) d = double(float(d));
  return s;
}

struct SpecialResult {
  const Special* special;
  bool skipped;     // an input the model's format cannot hold
  double expected;  // the rule's value in the model's format
  double vm;
  bool match;
};

bool Same(double a, double b, double tolUlp, const Format& f) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (a == b) return std::signbit(a) == std::signbit(b) || tolUlp > 0;
  if (tolUlp == 0 || std::isinf(a) || std::isinf(b)) return false;
  Big t(b), u(b);
  return UlpError(a, t.v, u.v, f) <= tolUlp;
}

// The rule's value in format f (the fp32 rule rounded: FLT_MAX saturates in fp24 and overflows in fp16).
double Expected(const Special& sp, const Format& f) {
  double e = std::isnan(sp.expected) ? sp.expected : RoundTo(sp.expected, f);
  if (sp.belowOne) e = std::min(e, 1 - std::ldexp(1.0, -f.p));
  return e;
}

// ---- output ----------------------------------------------------------------------------------------------

std::string Num(double x) {
  if (std::isinf(x)) return "inf";
  if (x == 0) return "0";
  return fmt::format("{:.3g}", x);
}
std::string Value(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "+inf" : "-inf";
  if (x == FLT_MAX) return "FLT_MAX";
  if (x == -FLT_MAX) return "-FLT_MAX";
  if (x == 0) return std::signbit(x) ? "-0" : "0";
  return fmt::format("{:a}", x).starts_with("0x1p") || std::fabs(x) >= 1e-3 ? fmt::format("{:.9g}", x) : fmt::format("{:a}", x);
}

struct Row {
  const Op* op;
  const Domain* domain;
  Stats stats;
  Bound bound;
};
struct ModelResult {
  Model model;
  std::vector<Row> rows;
  std::vector<SpecialResult> specials;
};

std::string Cell(std::string s) { return Replace(std::move(s), "|", "\\|"); }

std::string Markdown(const std::vector<ModelResult>& results, long samples) {
  std::string out;
  for (const ModelResult& r : results) {
    out += fmt::format("\n#### {} ({} samples per domain, one result per compared component; ULPs of {})\n\n", r.model.Name(), samples,
                       r.model.numerics.precision == vm::Precision::Fp32 ? "fp32" : ResultFormat(r.model, false).name);
    out += "| op | domain | results | unit | max ULP | mean ULP | bound | max abs error |\n|---|---|---|---|---|---|---|---|\n";
    for (const Row& row : r.rows) {
      const Stats& s = row.stats;
      std::string domain = row.domain->name;
      if (row.op->vertex && ResultFormat(r.model, false).p != kFp32.p) domain += " (vs: fp32)";
      out += fmt::format("| {}{} | {} | {}{} | {} | {} | {} | {} | {} |\n", row.op->name, row.op->vertex ? " (vs)" : "",
                         Cell(domain), s.samples, s.skipped ? fmt::format(" (+{} overflowing)", s.skipped) : "",
                         row.op->unit == Unit::Terms ? "Σ\\|terms\\|" : "result", Num(s.maxUlp),
                         Num(s.samples ? s.sumUlp / double(s.samples) : 0), Num(row.bound.maxUlp), Num(s.maxAbs));
    }
  }
  out += "\n#### Special values\n\n";
  out += "| case | rule (docs/vm.md) | fp32 value |";
  for (const ModelResult& r : results) out += " " + r.model.Name() + " |";
  out += "\n|---|---|---|";
  for (size_t i = 0; i < results.size(); ++i) out += "---|";
  out += "\n";
  if (results.empty()) return out;
  for (size_t i = 0; i < results[0].specials.size(); ++i) {
    const Special& sp = *results[0].specials[i].special;
    const double fp32 = Expected(sp, kFp32);
    out += fmt::format("| {} | {} | {} |", Cell(sp.name), Cell(sp.rule), Value(fp32));
    for (const ModelResult& r : results) {
      const SpecialResult& x = r.specials[i];
      bool known = ResultFormat(r.model, sp.vertex).p < kFp32.p && !sp.knownNarrow.empty();
      if (x.skipped) out += " — |";
      else if (x.match) out += Same(x.expected, fp32, 0, kFp32) ? " yes |" : " yes: " + Value(x.vm) + " |";
      else out += fmt::format(" **no**{}: {} (rule: {}) |", known ? " (known)" : "", Value(x.vm), Value(x.expected));
    }
    out += "\n";
  }
  return out;
}

nlohmann::json JsonNum(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(Value(x)); }

nlohmann::json Json(const std::vector<ModelResult>& results, long samples, uint64_t seed) {
  nlohmann::json j;
  j["samples"] = samples;
  j["seed"] = seed;
  j["models"] = nlohmann::json::array();
  for (const ModelResult& r : results) {
    nlohmann::json m;
    m["model"] = r.model.Name();
    m["format"] = ResultFormat(r.model, false).name;
    m["ops"] = nlohmann::json::array();
    for (const Row& row : r.rows) {
      const Stats& s = row.stats;
      m["ops"].push_back({{"op", row.op->name},
                          {"vertex", row.op->vertex},
                          {"domain", row.domain->name},
                          {"results", s.samples},
                          {"overflowing", s.skipped},
                          {"unit", row.op->unit == Unit::Terms ? "terms" : "result"},
                          {"max_ulp", JsonNum(s.maxUlp)},
                          {"mean_ulp", JsonNum(s.samples ? s.sumUlp / double(s.samples) : 0)},
                          {"max_abs", JsonNum(s.maxAbs)},
                          {"bound_ulp", JsonNum(row.bound.maxUlp)},
                          {"bound_reason", row.bound.why}});
    }
    m["specials"] = nlohmann::json::array();
    for (const SpecialResult& sr : r.specials)
      m["specials"].push_back({{"case", sr.special->name},
                               {"rule", sr.special->rule},
                               {"expected", JsonNum(sr.expected)},
                               {"skipped", sr.skipped},
                               {"vm", JsonNum(sr.vm)},
                               {"match", sr.match},
                               {"known_deviation", sr.special->knownNarrow}});
    j["models"].push_back(std::move(m));
  }
  return j;
}

bool UpdateDoc(const std::string& path, const std::string& body, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string doc = ss.str();
  const std::string begin = "<!-- accuracy:begin -->", end = "<!-- accuracy:end -->";
  size_t b = doc.find(begin), e = doc.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) {
    error = path + " has no '" + begin + "' ... '" + end + "' section";
    return false;
  }
  doc = doc.substr(0, b + begin.size()) + "\n" + body + "\n" + doc.substr(e);
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << doc;
    if (!out.flush()) {
      error = "cannot write " + tmp;
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = "cannot replace " + path;
    return false;
  }
  return true;
}

// ---- command line ----------------------------------------------------------------------------------------

constexpr const char* kUsage =
    "usage: hlslc_accuracy [options]\n"
    "  --samples N        results per op and domain (default 65536)\n"
    "  --seed N           seed of the sampled inputs (default 1)\n"
    "  --models LIST      comma-separated precision/math models (fp32/exact, fp24/d3d9, pp/exact, ...) or 'all'\n"
    "                     (default: all eight)\n"
    "  --ops LIST         comma-separated ops (default: all)\n"
    "  --json             JSON instead of markdown\n"
    "  --check            assert the bounds and the special-value rules; exit 1 naming each failure\n"
    "  --update-doc FILE  replace the section between <!-- accuracy:begin --> and <!-- accuracy:end --> in FILE\n";

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    size_t comma = s.find(',', start);
    if (comma == std::string::npos) comma = s.size();
    if (comma > start) out.push_back(s.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

std::optional<Model> ParseModel(const std::string& s) {
  size_t slash = s.find('/');
  if (slash == std::string::npos) return std::nullopt;
  auto p = vm::ParsePrecision(s.substr(0, slash));
  auto m = vm::ParseMathMode(s.substr(slash + 1));
  if (!p || !m || *p == vm::Precision::Ref) return std::nullopt;
  return Model{{*p, *m}, *p == vm::Precision::Pp};
}

int Main(int argc, char** argv) {
  long samples = 65536;
  uint64_t seed = 1;
  bool json = false, check = false;
  std::string doc;
  std::optional<std::vector<Model>> models;
  std::vector<std::string> opNames;
  auto number = [](const std::string& s, long lo, long hi, long& out) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size() && out >= lo && out <= hi;
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hlslc_accuracy: %s needs a value (see --help)\n", a.c_str());
        return std::nullopt;
      }
      return std::string(argv[++i]);
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--check") {
      check = true;
    } else if (a == "--samples" || a == "--seed") {
      auto v = value();
      long n = 0;
      if (!v) return 2;
      if (!number(*v, a == "--seed" ? 0 : 1, a == "--seed" ? std::numeric_limits<long>::max() : 100000000, n)) {
        std::fprintf(stderr, "hlslc_accuracy: %s takes a %s, not '%s'\n", a.c_str(),
                     a == "--seed" ? "non-negative integer" : "count from 1 to 100000000", v->c_str());
        return 2;
      }
      if (a == "--seed") seed = uint64_t(n);
      else samples = n;
    } else if (a == "--models") {
      auto v = value();
      if (!v) return 2;
      models.emplace();
      if (*v == "all") {
        for (vm::Precision p : {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp})
          for (vm::MathMode m : {vm::MathMode::Exact, vm::MathMode::D3D9}) models->push_back({{p, m}, p == vm::Precision::Pp});
      } else {
        for (const std::string& name : Split(*v)) {
          auto m = ParseModel(name);
          if (!m) {
            std::fprintf(stderr, "hlslc_accuracy: unknown model '%s' (precision fp32|fp24|fp16|pp, math exact|d3d9: fp24/d3d9)\n",
                         name.c_str());
            return 2;
          }
          models->push_back(*m);
        }
      }
    } else if (a == "--ops") {
      auto v = value();
      if (!v) return 2;
      opNames = Split(*v);
    } else if (a == "--update-doc") {
      auto v = value();
      if (!v) return 2;
      doc = *v;
    } else {
      std::fprintf(stderr, "hlslc_accuracy: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  std::vector<Op> ops = AllOps();
  for (const std::string& name : opNames)
    if (std::none_of(ops.begin(), ops.end(), [&](const Op& op) { return op.name == name; })) {
      std::fprintf(stderr, "hlslc_accuracy: unknown op '%s'\n", name.c_str());
      return 2;
    }
  if (!models) {
    models.emplace();
    for (vm::Precision p : {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp})
      for (vm::MathMode m : {vm::MathMode::Exact, vm::MathMode::D3D9}) models->push_back({{p, m}, p == vm::Precision::Pp});
  }
  std::vector<ModelResult> results;
  std::vector<std::string> failures;
  std::vector<Special> specials = Specials();
  for (const Model& model : *models) {
    ModelResult mr{model, {}, {}};
    for (const Op& op : ops) {
      if (!opNames.empty() && std::find(opNames.begin(), opNames.end(), op.name) == opNames.end()) continue;
      // vertex shaders are not affected by the pixel shader's precision: measured under the fp32 models only
      if (op.vertex && model.numerics.precision != vm::Precision::Fp32) continue;
      for (const Domain& d : op.domains) {
        std::string error;
        auto st = Measure(op, d, model, samples, seed, error);
        if (!st) {
          std::fprintf(stderr, "hlslc_accuracy: %s: %s\n", model.Name().c_str(), error.c_str());
          return 1;
        }
        Row row{&op, &d, *st, BoundFor(op, d, model)};
        if (check && !(st->maxUlp <= row.bound.maxUlp)) {
          const Inputs& w = st->worst;
          failures.push_back(fmt::format("{} {} [{}]: max {} ULP > bound {} ({}): vm {} exact {} at component {} of inputs "
                                         "({:a}, {:a}, {:a}, {:a}) ({:a}, {:a}, {:a}, {:a}) ({:a}, {:a}, {:a}, {:a})",
                                         model.Name(), op.name, d.name, Num(st->maxUlp), Num(row.bound.maxUlp), row.bound.why,
                                         Value(st->worstVm), Value(st->worstExact), st->worstComp, w[0][0], w[0][1], w[0][2],
                                         w[0][3], w[1][0], w[1][1], w[1][2], w[1][3], w[2][0], w[2][1], w[2][2], w[2][3]));
        }
        if (check && row.bound.absErr >= 0 && !(st->maxAbs <= row.bound.absErr) && !row.bound.knownAbs.empty())
          std::fprintf(stderr, "hlslc_accuracy: known deviation: %s %s [%s]: max absolute error %a > %a: %s\n", model.Name().c_str(),
                       op.name.c_str(), d.name.c_str(), st->maxAbs, row.bound.absErr, row.bound.knownAbs.c_str());
        else if (check && row.bound.absErr >= 0 && !(st->maxAbs <= row.bound.absErr))
          failures.push_back(fmt::format("{} {} [{}]: max absolute error {:a} > {:a} (MSDocs)", model.Name(), op.name, d.name,
                                         st->maxAbs, row.bound.absErr));
        mr.rows.push_back(std::move(row));
      }
    }
    for (const Special& sp : specials) {
      const Format& f = ResultFormat(model, sp.vertex);
      bool representable = true;
      for (const Vec4& v : sp.in)
        for (double x : v) representable = representable && (std::isnan(x) || RoundTo(x, f) == x);
      if (!representable) {
        mr.specials.push_back({&sp, true, kNaN, kNaN, true});
        continue;
      }
      std::string error;
      std::string text = sp.text;
      if (model.pp && !sp.vertex) text.insert(text.find(' '), "_pp");
      auto r = RunOnce(Header(sp.vertex) + text + "\n" + (sp.vertex ? "mov o0, r0\n" : "mov oC0, r0\n"), model, sp.in, error);
      if (!r) {
        std::fprintf(stderr, "hlslc_accuracy: %s: special %s: %s\n", model.Name().c_str(), sp.name.c_str(), error.c_str());
        return 1;
      }
      double v = (*r)[size_t(sp.comp)];
      double expected = Expected(sp, f);
      bool match = Same(v, expected, sp.tolerance, f);
      mr.specials.push_back({&sp, false, expected, v, match});
      if (check && !match && !(f.p < kFp32.p && !sp.knownNarrow.empty()))
        failures.push_back(fmt::format("{} special {}: vm {} but the rule '{}' gives {}", model.Name(), sp.name, Value(v), sp.rule,
                                       Value(expected)));
    }
    results.push_back(std::move(mr));
  }

  // d3d9 must really be worse than exact where it keeps fewer bits than the format holds (the first, typical
  // domain of each op; the same inputs under both math modes)
  for (const ModelResult& d3d9 : results) {
    if (d3d9.model.numerics.math != vm::MathMode::D3D9) continue;
    for (const ModelResult& exact : results) {
      if (exact.model.numerics.precision != d3d9.model.numerics.precision || exact.model.numerics.math != vm::MathMode::Exact) continue;
      for (const Row& rd : d3d9.rows)
        for (const Row& re : exact.rows) {
          int bits = D3d9Bits(rd.op->name);
          const Format& f = ResultFormat(d3d9.model, rd.op->vertex);
          if (re.op != rd.op || re.domain != rd.domain || rd.domain != &rd.op->domains[0] || !bits || bits > f.p - 1) continue;
          if (check && !(rd.stats.maxUlp > re.stats.maxUlp))
            failures.push_back(fmt::format("{} {} [{}]: d3d9 max {} ULP is not worse than exact ({} ULP) though it keeps {} bits",
                                           d3d9.model.Name(), rd.op->name, rd.domain->name, Num(rd.stats.maxUlp),
                                           Num(re.stats.maxUlp), bits));
        }
    }
  }
  if (check) {
    for (const std::string& f : failures) std::fprintf(stderr, "hlslc_accuracy: FAIL %s\n", f.c_str());
    size_t n = 0;
    for (const ModelResult& r : results) n += r.rows.size() + r.specials.size();
    if (!failures.empty()) {
      std::fprintf(stderr, "hlslc_accuracy: %zu of %zu checks failed\n", failures.size(), n);
      return 1;
    }
    std::printf("hlslc_accuracy: %zu checks passed (%zu models, %ld results per domain)\n", n, results.size(), samples);
    return 0;
  }
  if (!doc.empty()) {
    std::string error;
    if (!UpdateDoc(doc, Markdown(results, samples), error)) {
      std::fprintf(stderr, "hlslc_accuracy: %s\n", error.c_str());
      return 1;
    }
    return 0;
  }
  if (json) std::printf("%s\n", Json(results, samples, seed).dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  else std::fputs(Markdown(results, samples).c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace hlslc::accuracy

int main(int argc, char** argv) {
  int rc = hlslc::accuracy::Main(argc, argv);
  mpfr_free_cache();  // MPFR's cached constants, so leak checkers see a clean exit
  return rc;
}

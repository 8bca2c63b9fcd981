// SARIF 2.1.0 (OASIS Static Analysis Results Interchange Format) for the diagnostics, so code-scanning tools
// and editors show them: one run, the tool's rules are the X codes that occur, one result per diagnostic.
// The mapping is documented in docs/diagnostics.md.
#include <fmt/format.h>

#include <cctype>
#include <map>
#include <nlohmann/json.hpp>

#include "compiler/support/diag.h"

namespace hlslc {

const char* DiagCodeSummary(int code) {
  // The meaning column of docs/diagnostics.md.
  static constexpr std::pair<int, const char*> kCodes[] = {
      {1004, "unterminated comment"},
      {1005, "unterminated string"},
      {1009, "malformed preprocessor directive"},
      {1010, "#else or #elif misuse"},
      {1011, "#endif without #if"},
      {1012, "missing #endif"},
      {1503, "#error"},
      {1507, "failed to open source file"},
      {1508, "recursive or too deep #include"},
      {1510, "runaway macro expansion"},
      {1511, "#if expression nested too deeply"},
      {3000, "syntax error"},
      {3003, "redefinition"},
      {3004, "undeclared identifier"},
      {3013, "no matching function for the arguments"},
      {3014, "incorrect number of arguments to numeric-type constructor"},
      {3017, "cannot implicitly convert"},
      {3018, "invalid subscript"},
      {3020, "type mismatch"},
      {3025, "l-value specifies const object"},
      {3095, "nested too deeply"},
      {3206, "implicit truncation of vector type"},
      {3500, "recursive function call"},
      {3501, "entrypoint not found"},
      {3502, "input parameter missing semantics"},
      {3503, "return value missing semantics"},
      {3504, "array index out of bounds"},
      {3568, "unknown pragma ignored"},
      {4502, "invalid input/output semantic for the profile"},
      {4532, "cannot map expression to the instruction set"},
      {4559, "too many constant registers"},
      {4560, "too many temporary registers"},
      {4561, "too many inputs or samplers for the profile"},
      {4562, "too many register read ports for the profile"},
      {4563, "too many dependent texture reads for the profile"},
      {4564, "flow control nested too deeply for the profile"},
      {4565, "swizzle not supported by the profile"},
      {4566, "modifier not supported by the profile"},
      {4570, "texture coordinate clamped to 0..1 by texcoord"},
      {5608, "too many instruction slots"},
      {5609, "too many texture instruction slots"},
      {8000, "internal error"},
      {9001, "not supported by hlslc"},
      {9002, "effect without compiled shaders"},
      {9003, "unknown profile"},
      {9004, "too many errors"},
      {9005, "command-line option without effect"},
  };
  for (const auto& [c, text] : kCodes)
    if (c == code) return text;
  return "hlslc diagnostic";
}

std::string PathToUri(const std::string& path) {
  // RFC 3986: unreserved characters and '/' stay, every other byte is percent-encoded (':' too, so a relative
  // path never reads as a scheme). Backslashes are separators.
  std::string out;
  bool absolute = !path.empty() && (path[0] == '/' || path[0] == '\\');
  if (absolute) out = "file://";
  for (char c : path) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '\\') out += '/';
    else if (std::isalnum(u) && u < 0x80) out += c;
    else if (c == '-' || c == '.' || c == '_' || c == '~' || c == '/') out += c;
    else out += fmt::format("%{:02X}", int(u));
  }
  return out;
}

std::string SarifLog(const DiagEngine& diags, const std::string& toolVersion, const std::string& baseUri) {
  using Json = nlohmann::ordered_json;
  const SourceManager& sm = diags.Sources();
  Json rules = Json::array(), artifacts = Json::array(), results = Json::array();
  std::map<int, size_t> ruleIndex;
  std::map<std::string, size_t> artifactIndex;
  for (const Diagnostic& d : diags.All()) {
    std::string id = fmt::format("X{}", d.code);
    auto rule = ruleIndex.find(d.code);
    if (rule == ruleIndex.end()) {
      rule = ruleIndex.emplace(d.code, rules.size()).first;
      Json r;
      r["id"] = id;
      r["shortDescription"]["text"] = DiagCodeSummary(d.code);
      rules.push_back(std::move(r));
    }
    Json res;
    res["ruleId"] = id;
    res["ruleIndex"] = rule->second;
    res["level"] = d.severity == Severity::Error ? "error" : d.severity == Severity::Warning ? "warning" : "note";
    res["message"]["text"] = d.message;
    res["locations"] = Json::array();
    if (d.loc.Valid()) {
      const std::string& file = sm.Name(d.loc.file);
      std::string uri = PathToUri(file);
      bool relative = uri.rfind("file:", 0) != 0;
      auto art = artifactIndex.find(file);
      if (art == artifactIndex.end()) {
        art = artifactIndex.emplace(file, artifacts.size()).first;
        Json a;
        a["location"]["uri"] = uri;
        if (relative && !baseUri.empty()) a["location"]["uriBaseId"] = "%SRCROOT%";
        artifacts.push_back(std::move(a));
      }
      Json phys;
      phys["artifactLocation"]["uri"] = uri;
      if (relative && !baseUri.empty()) phys["artifactLocation"]["uriBaseId"] = "%SRCROOT%";
      phys["artifactLocation"]["index"] = art->second;
      phys["region"]["startLine"] = d.loc.line;
      if (d.loc.col) {
        // SARIF's endColumn is the column after the region; ours is the last column of the range.
        phys["region"]["startColumn"] = d.loc.col;
        phys["region"]["endColumn"] = (d.loc.endCol > d.loc.col ? d.loc.endCol : d.loc.col) + 1;
      }
      Json loc;
      loc["physicalLocation"] = std::move(phys);
      res["locations"].push_back(std::move(loc));
    }
    results.push_back(std::move(res));
  }
  Json driver;
  driver["name"] = "hlslc";
  driver["version"] = toolVersion;
  driver["rules"] = std::move(rules);
  Json run;
  run["tool"]["driver"] = std::move(driver);
  if (!baseUri.empty()) run["originalUriBaseIds"]["%SRCROOT%"]["uri"] = baseUri;
  run["artifacts"] = std::move(artifacts);
  run["results"] = std::move(results);
  Json log;
  log["$schema"] = "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/"
                   "sarif-schema-2.1.0.json";
  log["version"] = "2.1.0";
  log["runs"] = Json::array({std::move(run)});
  return log.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace hlslc

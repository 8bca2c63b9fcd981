// Source files, locations and diagnostics. One SourceManager and one DiagEngine per compilation: no global state.
#pragma once
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace hlslc {

struct SourceLoc {
  uint32_t file = 0;      // presumed file name (after #line), index into SourceManager::names
  uint32_t line = 0;      // presumed line, 1-based; 0 = no location
  uint32_t col = 0;       // 1-based
  uint32_t endCol = 0;    // last column of the range on the same line (inclusive), 0 = unknown
  uint32_t physFile = 0;  // physical file, for printing the source line
  uint32_t physLine = 0;
  bool Valid() const { return line != 0; }
};

class SourceManager {
 public:
  uint32_t AddFile(std::string name, std::string text);  // returns physical file id (also a name id)
  uint32_t AddName(const std::string& name);              // presumed names from #line
  const std::string& Name(uint32_t id) const { return names_[id]; }
  const std::string& Text(uint32_t id) const { return texts_[id]; }
  std::string LineText(uint32_t physFile, uint32_t line) const;

 private:
  std::vector<std::string> names_;
  std::vector<std::string> texts_;
};

enum class Severity { Note, Warning, Error };
enum class DiagFormat { Fxc, Clang, Json, Sarif };

struct Diagnostic {
  Severity severity = Severity::Error;
  int code = 0;  // fxc number: 3004 prints as X3004
  SourceLoc loc;
  std::string message;
};

class DiagEngine {
 public:
  explicit DiagEngine(const SourceManager& sm) : sm_(sm) {}
  void Error(const SourceLoc& loc, int code, std::string message);
  void Warning(const SourceLoc& loc, int code, std::string message);
  // A diagnostic without a location that is never merged with another (the option warnings in the JSON and
  // SARIF forms, X9005): it bypasses the same-place deduplication and the limits.
  void AddUnlocated(Severity sev, int code, std::string message);
  void DisableWarning(int code) { disabled_.insert(code); }
  void SetWarningsAsErrors(bool on) { werror_ = on; }
  bool HasErrors() const { return errors_ > 0; }
  // A fresh engine with this one's settings (disabled warnings, warnings as errors) and no diagnostics, for a
  // trial compile whose diagnostics are kept (Absorb) or dropped.
  DiagEngine Fork() const;
  // Reports every diagnostic of `other` (a Fork of this engine) here, as it was reported there.
  void Absorb(const DiagEngine& other);
  int ErrorCount() const { return errors_; }
  const std::vector<Diagnostic>& All() const { return diags_; }
  // Stop reporting after this many errors (cascades help nobody): the parser stops, and any later error or
  // warning is counted but not kept; one X9004 "too many errors" closes the list. Warnings are capped the same way.
  static constexpr int kMaxErrors = 50;
  static constexpr int kMaxWarnings = 100;
  bool TooMany() const { return errors_ >= kMaxErrors; }

  // One diagnostic as text (Fxc, Clang) or as one JSON object on one line (Json).
  std::string Format(const Diagnostic& d, DiagFormat format, bool color) const;
  // Every diagnostic: text lines, or for Json the whole array (one object a line), or for Sarif a complete
  // SARIF 2.1.0 log (compiler/support/sarif.cpp). JSON is written with nlohmann-json: always valid, invalid
  // UTF-8 replaced by U+FFFD.
  std::string FormatAll(DiagFormat format, bool color) const;
  const SourceManager& Sources() const { return sm_; }

 private:
  const SourceManager& sm_;
  std::vector<Diagnostic> diags_;
  std::set<std::pair<uint64_t, int>> seen_;
  std::set<int> disabled_;
  bool werror_ = false;
  int errors_ = 0;
  int warnings_ = 0;
  bool stopped_ = false;
  void Add(Severity sev, const SourceLoc& loc, int code, std::string message);
};

// The one-line summary of a diagnostic code (3004 -> "undeclared identifier"), for SARIF rule descriptions;
// "hlslc diagnostic" for a code without one.
const char* DiagCodeSummary(int code);
// A SARIF 2.1.0 log of `diags` (sarif.cpp). Relative file names are relative to the %SRCROOT% base, which is
// `baseUri` (a file:// URI ending in '/', normally the working directory; empty = no originalUriBaseIds).
std::string SarifLog(const DiagEngine& diags, const std::string& toolVersion, const std::string& baseUri);
// A path as a URI reference: relative paths stay relative (percent-encoded), absolute ones become file:// URIs.
std::string PathToUri(const std::string& path);

// A JSON string body: quotes, backslashes and control bytes escaped, invalid UTF-8 replaced by U+FFFD.
std::string JsonEscape(const std::string& s);
// Control bytes (other than tab) as \xNN, so a diagnostic never prints raw NUL or escape sequences.
std::string Printable(const std::string& s);

}  // namespace hlslc

#include "compiler/support/diag.h"

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

namespace hlslc {

uint32_t SourceManager::AddFile(std::string name, std::string text) {
  names_.push_back(std::move(name));
  texts_.push_back(std::move(text));
  return uint32_t(names_.size() - 1);
}

uint32_t SourceManager::AddName(const std::string& name) {
  for (uint32_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  names_.push_back(name);
  texts_.emplace_back();
  return uint32_t(names_.size() - 1);
}

std::string SourceManager::LineText(uint32_t physFile, uint32_t line) const {
  if (physFile >= texts_.size() || line == 0) return {};
  const std::string& t = texts_[physFile];
  size_t pos = 0;
  for (uint32_t l = 1; l < line; ++l) {
    pos = t.find('\n', pos);
    if (pos == std::string::npos) return {};
    ++pos;
  }
  size_t end = t.find('\n', pos);
  std::string s = t.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

void DiagEngine::Add(Severity sev, const SourceLoc& loc, int code, std::string message) {
  if (stopped_) {
    if (sev == Severity::Error) ++errors_;
    return;
  }
  // The same diagnostic at the same place is reported once (inlined functions would otherwise repeat it).
  uint64_t key = (uint64_t(loc.file) << 48) ^ (uint64_t(loc.line) << 20) ^ loc.col;
  if (!seen_.insert({key, code}).second) return;
  if (sev == Severity::Warning && ++warnings_ > kMaxWarnings) return;  // the rest of the warnings are dropped
  diags_.push_back({sev, code, loc, Printable(message)});
  if (sev == Severity::Error && ++errors_ >= kMaxErrors) {
    diags_.push_back({Severity::Error, 9004, loc,
                      fmt::format("too many errors ({}); compilation stopped", kMaxErrors)});
    stopped_ = true;
  }
}

DiagEngine DiagEngine::Fork() const {
  DiagEngine d(sm_);
  d.disabled_ = disabled_;
  d.werror_ = werror_;
  return d;
}

void DiagEngine::Absorb(const DiagEngine& other) {
  for (const Diagnostic& d : other.diags_) {
    if (d.code == 9004) continue;  // the fork's own "too many errors": Add closes this list where it must
    if (!d.loc.Valid())
      AddUnlocated(d.severity, d.code, d.message);
    else
      Add(d.severity, d.loc, d.code, d.message);
  }
}

void DiagEngine::AddUnlocated(Severity sev, int code, std::string message) {
  diags_.push_back({sev, code, SourceLoc{}, Printable(message)});
  if (sev == Severity::Error) ++errors_;
}

void DiagEngine::Error(const SourceLoc& loc, int code, std::string message) {
  Add(Severity::Error, loc, code, std::move(message));
}

void DiagEngine::Warning(const SourceLoc& loc, int code, std::string message) {
  if (disabled_.count(code)) return;
  Add(werror_ ? Severity::Error : Severity::Warning, loc, code, std::move(message));
}

std::string Printable(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t') || u == 0x7f) out += fmt::format("\\x{:02x}", int(u));
    else out += c;
  }
  return out;
}

namespace {

// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlongs, no surrogates, <= U+10FFFF), or 0.
size_t Utf8Length(const std::string& s, size_t i) {
  auto b = [&](size_t k) { return k < s.size() ? static_cast<unsigned char>(s[k]) : 0u; };
  unsigned c = b(i);
  auto cont = [&](size_t k) { return (b(k) & 0xC0u) == 0x80u; };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    unsigned c1 = b(i + 1);
    if (c == 0xE0 && c1 < 0xA0) return 0;
    if (c == 0xED && c1 > 0x9F) return 0;
    return cont(i + 1) && cont(i + 2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    unsigned c1 = b(i + 1);
    if (c == 0xF0 && c1 < 0x90) return 0;
    if (c == 0xF4 && c1 > 0x8F) return 0;
    return cont(i + 1) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  }
  return 0;
}

}  // namespace

std::string JsonEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 2);
  for (size_t i = 0; i < s.size();) {
    char c = s[i];
    unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x80) {
      size_t n = Utf8Length(s, i);
      if (n == 0) {
        out += "\\ufffd";
        ++i;
      } else {
        out.append(s, i, n);
        i += n;
      }
      continue;
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (u < 0x20 || u == 0x7f) out += fmt::format("\\u{:04x}", int(u));
        else out += c;
    }
    ++i;
  }
  return out;
}

std::string DiagEngine::Format(const Diagnostic& d, DiagFormat format, bool color) const {
  const char* sev = d.severity == Severity::Error ? "error" : d.severity == Severity::Warning ? "warning" : "note";
  std::string file = d.loc.Valid() ? sm_.Name(d.loc.file) : std::string();
  if (format == DiagFormat::Json || format == DiagFormat::Sarif) {
    nlohmann::ordered_json j;
    j["file"] = file;
    j["line"] = d.loc.line;
    j["column"] = d.loc.col;
    j["endColumn"] = d.loc.endCol ? d.loc.endCol : d.loc.col;
    j["severity"] = sev;
    j["code"] = fmt::format("X{}", d.code);
    j["message"] = d.message;
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  const char* on = "";
  const char* off = "";
  if (color) {
    on = d.severity == Severity::Error ? "\x1b[1;31m" : "\x1b[1;35m";
    off = "\x1b[0m";
  }
  std::string where;
  if (format == DiagFormat::Clang) {
    where = d.loc.Valid() ? fmt::format("{}:{}:{}: ", file, d.loc.line, d.loc.col) : std::string();
    std::string s = fmt::format("{}{}{}{}: X{}: {}", where, on, sev, off, d.code, d.message);
    if (d.loc.Valid()) {
      std::string line = sm_.LineText(d.loc.physFile, d.loc.physLine);
      if (!line.empty()) {
        std::string caret;
        for (uint32_t i = 1; i < d.loc.col && i <= line.size(); ++i) caret += line[i - 1] == '\t' ? '\t' : ' ';
        caret += '^';
        for (uint32_t i = d.loc.col; i < d.loc.endCol; ++i) caret += '~';
        s += "\n" + line + "\n" + caret;
      }
    }
    return s;
  }
  if (d.loc.Valid()) {
    if (d.loc.endCol > d.loc.col)
      where = fmt::format("{}({},{}-{}): ", file, d.loc.line, d.loc.col, d.loc.endCol);
    else
      where = fmt::format("{}({},{}): ", file, d.loc.line, d.loc.col);
  }
  return fmt::format("{}{}{}{} X{}: {}", where, on, sev, off, d.code, d.message);
}

std::string DiagEngine::FormatAll(DiagFormat format, bool color) const {
  if (format == DiagFormat::Sarif) {
    std::error_code ec;
    std::filesystem::path cwd = std::filesystem::current_path(ec);
    std::string base = ec ? std::string() : PathToUri(cwd.string());
    if (!base.empty() && base.back() != '/') base += '/';
    return SarifLog(*this, HLSLC_VERSION, base);
  }
  if (format == DiagFormat::Json) {
    // One object a line, so the array reads (and greps) like the text form.
    std::string out = "[";
    for (size_t i = 0; i < diags_.size(); ++i) out += (i ? ",\n  " : "\n  ") + Format(diags_[i], format, false);
    return out + (diags_.empty() ? "]\n" : "\n]\n");
  }
  std::string out;
  for (const Diagnostic& d : diags_) out += Format(d, format, color) + "\n";
  return out;
}

}  // namespace hlslc

#include "compiler/pp/preprocessor.h"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <filesystem>

namespace hlslc {

namespace {
constexpr int kMaxIncludeDepth = 64;
constexpr int kMaxExpansionDepth = 200;
constexpr size_t kMaxExpansionWork = 2'000'000;  // tokens rescanned inside expansions
constexpr size_t kMaxExpansions = 250'000;  // macro invocations per compilation (a large real shader uses thousands)

std::string Dir(const std::string& path) {
  auto p = std::filesystem::path(path).parent_path().string();
  return p;
}
std::string Join(const std::string& dir, const std::string& name) {
  if (dir.empty() || (!name.empty() && name[0] == '/')) return name;
  return (std::filesystem::path(dir) / name).lexically_normal().string();
}
}  // namespace

Preprocessor::Preprocessor(SourceManager& sm, DiagEngine& diags, PreprocessOptions options)
    : sm_(sm), diags_(diags), options_(std::move(options)) {
  for (auto& [name, value] : options_.defines) {
    Macro m;
    uint32_t id = sm_.AddFile("<command line>", value);
    m.body = Lex(value, id, diags_);
    m.body.pop_back();  // End token
    macros_[name] = std::move(m);
  }
}

std::vector<Token> Preprocessor::Run(const std::string& path, const std::string& text) {
  ProcessFile(path, text, 0);
  Token end;
  end.kind = TokenKind::End;
  if (!out_.empty()) end.loc = out_.back().loc;
  out_.push_back(end);
  return std::move(out_);
}

void Preprocessor::Emit(Token t) { out_.push_back(std::move(t)); }

void Preprocessor::ProcessFile(const std::string& path, const std::string& text, int depth) {
  uint32_t fileId = sm_.AddFile(path, text);
  std::vector<Token> toks = Lex(text, fileId, diags_);
  if (out_.empty() && macros_.empty() && !expansionOverflow_ &&
      std::none_of(toks.begin(), toks.end(), [](const Token& t) { return t.startOfLine && t.Is("#"); })) {
    // The main file with no directive and nothing to expand: the output is its tokens as Lex made them (their
    // presumed file and line are the physical ones, no #line can change them), less the End token.
    toks.pop_back();
    out_ = std::move(toks);
    return;
  }
  out_.reserve(out_.size() + toks.size());  // one allocation, not a doubling copy of a large file's tokens
  uint32_t savedPresumed = presumedFile_;
  int savedDelta = lineDelta_;
  presumedFile_ = fileId;
  lineDelta_ = 0;
  includeStack_.push_back(path);
  std::vector<Cond> conds;
  auto active = [&] { return conds.empty() || conds.back().active; };
  std::vector<Token> pending;  // text tokens awaiting expansion (kept per run so function-like calls span lines)
  int parens = 0;              // parenthesis depth of `pending`
  auto flush = [&] {
    if (pending.empty()) return;
    if (macros_.empty() && !expansionOverflow_) {
      // Nothing can expand (Expand would copy every token unchanged): move the run straight to the output.
      for (Token& t : pending) Emit(std::move(t));
      pending.clear();
      return;
    }
    std::vector<std::string> disabled;
    for (Token& t : Expand(pending, disabled, 0)) Emit(std::move(t));
    pending.clear();
  };
  size_t i = 0;
  while (i < toks.size() && toks[i].kind != TokenKind::End) {
    if (toks[i].startOfLine && toks[i].Is("#")) {
      flush();
      parens = 0;
      std::vector<Token> line;
      SourceLoc hashLoc = toks[i].loc;
      ++i;
      while (i < toks.size() && toks[i].kind != TokenKind::End && !toks[i].startOfLine) line.push_back(toks[i++]);
      for (Token& t : line) {
        t.loc.file = presumedFile_;
        t.loc.line = uint32_t(int(t.loc.physLine) + lineDelta_);
      }
      if (line.empty()) continue;  // null directive
      const std::string& name = line[0].text;
      bool conditional = name == "if" || name == "ifdef" || name == "ifndef" || name == "elif" || name == "else" ||
                         name == "endif";
      if (!active() && !conditional) continue;
      (void)hashLoc;
      Directive(line, path, depth, conds);
      continue;
    }
    Token t = std::move(toks[i++]);
    if (!active()) continue;
    t.loc.file = presumedFile_;
    t.loc.line = uint32_t(int(t.loc.physLine) + lineDelta_);
    if (pending.empty() && macros_.empty() && !expansionOverflow_) {
      // As flush() would do with it: nothing can expand, and the macros change only at a directive (which
      // flushes first, and resets `parens`).
      Emit(std::move(t));
      continue;
    }
    if (t.Is("(")) ++parens;
    else if (t.Is(")")) --parens;
    bool boundary = parens <= 0 && t.kind != TokenKind::Identifier;
    pending.push_back(std::move(t));
    // Expand in pieces, so memory stays one copy of the tokens: after a token that is not an identifier, outside
    // parentheses, no macro invocation can still be open (a function-like macro's name must come right before
    // its '(', and an object-like macro's expansion has already ended).
    if (boundary && pending.size() >= 4096) {
      flush();
      parens = 0;
    }
  }
  flush();
  if (!conds.empty()) diags_.Error(toks.back().loc, 1012, "unexpected end of file in conditional directive: missing #endif");
  includeStack_.pop_back();
  presumedFile_ = savedPresumed;
  lineDelta_ = savedDelta;
}

void Preprocessor::Directive(std::vector<Token>& line, const std::string& path, int depth, std::vector<Cond>& conds) {
  const std::string name = line[0].text;
  const SourceLoc loc = line[0].loc;
  auto rest = std::vector<Token>(line.begin() + 1, line.end());
  bool parentActive = conds.empty() || conds.back().active;
  if (name == "ifdef" || name == "ifndef") {
    if (rest.empty() || rest[0].kind != TokenKind::Identifier) {
      diags_.Error(loc, 1009, fmt::format("#{} requires an identifier", name));
      conds.push_back({false, true, parentActive, false});
      return;
    }
    bool def = macros_.count(rest[0].text) > 0;
    bool take = parentActive && (name == "ifdef" ? def : !def);
    conds.push_back({take, take, parentActive, false});
    return;
  }
  if (name == "if") {
    bool take = parentActive && EvalCondition(rest, loc);
    conds.push_back({take, take, parentActive, false});
    return;
  }
  if (name == "elif" || name == "else" || name == "endif") {
    if (conds.empty()) {
      diags_.Error(loc, 1010, fmt::format("#{} without #if", name));
      return;
    }
    Cond& c = conds.back();
    if (name == "endif") {
      conds.pop_back();
      return;
    }
    if (c.sawElse) {
      diags_.Error(loc, 1011, fmt::format("#{} after #else", name));
      return;
    }
    if (name == "else") {
      c.sawElse = true;
      c.active = c.parentActive && !c.taken;
      c.taken = true;
      return;
    }
    bool take = c.parentActive && !c.taken && EvalCondition(rest, loc);
    c.active = take;
    c.taken = c.taken || take;
    return;
  }
  if (name == "define") {
    if (rest.empty() || rest[0].kind != TokenKind::Identifier) {
      diags_.Error(loc, 1009, "#define requires a macro name");
      return;
    }
    Macro m;
    size_t i = 1;
    if (rest.size() > 1 && rest[1].Is("(") && !rest[1].spaceBefore) {
      m.functionLike = true;
      i = 2;
      bool ok = false;
      while (i < rest.size()) {
        if (rest[i].Is(")")) {
          ok = true;
          ++i;
          break;
        }
        if (rest[i].Is("...")) {
          m.variadic = true;
          m.params.push_back("__VA_ARGS__");
        } else if (rest[i].kind == TokenKind::Identifier) {
          m.params.push_back(rest[i].text);
        } else if (!rest[i].Is(",")) {
          break;
        }
        ++i;
      }
      if (!ok) {
        diags_.Error(rest[std::min(i, rest.size() - 1)].loc, 1009, "invalid macro parameter list");
        return;
      }
    }
    m.body.assign(rest.begin() + long(i), rest.end());
    macros_[rest[0].text] = std::move(m);
    return;
  }
  if (name == "undef") {
    if (rest.empty() || rest[0].kind != TokenKind::Identifier) {
      diags_.Error(loc, 1009, "#undef requires a macro name");
      return;
    }
    macros_.erase(rest[0].text);
    return;
  }
  if (name == "include") {
    std::vector<std::string> disabled;
    std::vector<Token> arg = rest;
    if (!arg.empty() && arg[0].kind == TokenKind::Identifier) arg = Expand(rest, disabled, 0);
    std::string file;
    bool angled = false;
    if (!arg.empty() && arg[0].kind == TokenKind::String && arg[0].text.size() >= 2) {
      file = arg[0].text.substr(1, arg[0].text.size() - 2);
      angled = arg[0].text[0] == '<';  // a header name <dir\file.fxh>, lexed whole
    } else if (!arg.empty() && arg[0].Is("<")) {
      angled = true;
      for (size_t k = 1; k < arg.size() && !arg[k].Is(">"); ++k) file += arg[k].text;
    } else {
      diags_.Error(loc, 1009, "#include expects \"FILENAME\" or <FILENAME>");
      return;
    }
    // Windows paths: "shaders\\common.fxh" and <shaders\common.fxh> name shaders/common.fxh, as fxc reads them.
    std::replace(file.begin(), file.end(), '\\', '/');
    for (size_t k = file.find("//"); k != std::string::npos && k > 0; k = file.find("//")) file.erase(k, 1);
    if (depth + 1 >= kMaxIncludeDepth) {
      diags_.Error(loc, 1508, fmt::format("#include nested too deeply (limit {})", kMaxIncludeDepth));
      return;
    }
    std::vector<std::string> candidates;
    if (!angled) candidates.push_back(Join(Dir(path), file));
    for (const std::string& dir : options_.includeDirs) candidates.push_back(Join(dir, file));
    if (angled || file.empty() || file[0] == '/') candidates.push_back(file);
    for (const std::string& cand : candidates) {
      if (!options_.readFile) break;
      auto text = options_.readFile(cand);
      if (options_.includeTrace)
        *options_.includeTrace += fmt::format("{}({}): #include {}{}{} -> {}{}\n", sm_.Name(loc.file), loc.line,
                                              angled ? '<' : '"', file, angled ? '>' : '"', cand,
                                              text ? "" : " (not found)");
      if (!text) continue;
      if (std::find(includeStack_.begin(), includeStack_.end(), cand) != includeStack_.end()) {
        diags_.Error(loc, 1508, fmt::format("recursive #include of '{}'", file));
        return;
      }
      if (std::vector<std::string>* seen = options_.includedFiles)
        if (std::find(seen->begin(), seen->end(), cand) == seen->end()) seen->push_back(cand);
      ProcessFile(cand, *text, depth + 1);
      return;
    }
    diags_.Error(loc, 1507, fmt::format("failed to open source file: '{}'", file));
    return;
  }
  if (name == "line") {
    std::vector<std::string> disabled;
    auto arg = Expand(rest, disabled, 0);
    if (arg.empty() || arg[0].kind != TokenKind::IntLit) {
      diags_.Error(loc, 1009, "#line requires a line number");
      return;
    }
    int n = std::atoi(arg[0].text.c_str());
    // The line after the directive gets number n.
    lineDelta_ = n - int(loc.physLine) - 1;
    if (arg.size() > 1 && arg[1].kind == TokenKind::String && arg[1].text.size() >= 2) {
      // The name is a string literal: \\ and \" are escapes (as ToText writes them).
      std::string body = arg[1].text.substr(1, arg[1].text.size() - 2), fileName;
      for (size_t k = 0; k < body.size(); ++k) {
        if (body[k] == '\\' && k + 1 < body.size() && (body[k + 1] == '\\' || body[k + 1] == '"')) ++k;
        fileName += body[k];
      }
      presumedFile_ = sm_.AddName(fileName);
    }
    return;
  }
  if (name == "error") {
    std::string msg;
    for (const Token& t : rest) msg += (msg.empty() ? "" : " ") + t.text;
    diags_.Error(loc, 1503, fmt::format("#error {}", msg));
    return;
  }
  if (name == "pragma") {
    if (!rest.empty() && rest[0].text == "pack_matrix") {
      std::string mode;
      for (const Token& t : rest)
        if (t.text == "row_major" || t.text == "column_major") mode = t.text;
      if (mode.empty()) {
        diags_.Warning(loc, 3568, "unknown pack_matrix mode; expected row_major or column_major");
        return;
      }
      Token p;
      p.kind = TokenKind::Pragma;
      p.text = mode;
      p.loc = loc;
      Emit(p);
      return;
    }
    if (!rest.empty() && rest[0].text == "warning") {
      // #pragma warning(disable: 3206 3571)
      bool disable = false;
      for (const Token& t : rest) {
        if (t.text == "disable") disable = true;
        else if (t.text == "default" || t.text == "error" || t.text == "once") disable = false;
        else if (disable && t.kind == TokenKind::IntLit) diags_.DisableWarning(std::atoi(t.text.c_str()));
      }
      return;
    }
    if (!rest.empty() && (rest[0].text == "once" || rest[0].text == "def")) return;
    diags_.Warning(loc, 3568, fmt::format("'{}' : unknown pragma ignored", rest.empty() ? "" : rest[0].text));
    return;
  }
  diags_.Error(loc, 1009, fmt::format("invalid preprocessor directive '#{}'", name));
}

std::vector<Token> Preprocessor::Expand(const std::vector<Token>& in, std::vector<std::string>& disabled, int depth) {
  std::vector<Token> out;
  if (depth > kMaxExpansionDepth || expansionOverflow_) {
    if (!expansionOverflow_ && !in.empty())
      diags_.Error(in[0].loc, 1510, fmt::format("macro expansion nested too deeply (limit {})", kMaxExpansionDepth));
    expansionOverflow_ = true;
    return out;
  }
  for (size_t i = 0; i < in.size(); ++i) {
    const Token& t = in[i];
    // Work inside expansions is bounded too: macros that multiply (A1 = A0 x10, A2 = A1 x10, ...) copy tokens
    // at every level long before they reach the invocation limit.
    if (depth > 0 && ++expansionWork_ > kMaxExpansionWork) {
      if (!expansionOverflow_) diags_.Error(t.loc, 1510, "runaway macro expansion");
      expansionOverflow_ = true;
      return out;
    }
    auto it = t.kind == TokenKind::Identifier ? macros_.find(t.text) : macros_.end();
    if (it == macros_.end() || std::find(disabled.begin(), disabled.end(), t.text) != disabled.end()) {
      out.push_back(t);
      continue;
    }
    if (++expansions_ > kMaxExpansions) {
      if (!expansionOverflow_) diags_.Error(t.loc, 1510, "runaway macro expansion");
      expansionOverflow_ = true;
      return out;
    }
    const Macro& m = it->second;  // no #define can run during an expansion, so the reference stays valid
    std::vector<Token> body;
    if (!m.functionLike) {
      body = m.body;
    } else {
      if (i + 1 >= in.size() || !in[i + 1].Is("(")) {
        out.push_back(t);
        continue;
      }
      std::vector<std::vector<Token>> args(1);
      int level = 0;
      size_t j = i + 2;
      bool closed = false;
      for (; j < in.size(); ++j) {
        if (in[j].Is("(")) ++level;
        if (in[j].Is(")")) {
          if (level == 0) {
            closed = true;
            break;
          }
          --level;
        }
        if (in[j].Is(",") && level == 0 && !(m.variadic && args.size() == m.params.size())) {
          args.emplace_back();
          continue;
        }
        args.back().push_back(in[j]);
      }
      if (!closed) {
        diags_.Error(t.loc, 1009, fmt::format("unexpected end of file in macro '{}' argument list", t.text));
        return out;
      }
      if (m.params.empty() && args.size() == 1 && args[0].empty()) args.clear();
      if (args.size() != m.params.size()) {
        diags_.Error(t.loc, 1009, fmt::format("macro '{}' expects {} arguments, {} given", t.text, m.params.size(), args.size()));
        i = j;
        continue;
      }
      // Substitute: #param stringizes, ## pastes, other params are fully expanded first.
      for (size_t k = 0; k < m.body.size(); ++k) {
        const Token& b = m.body[k];
        auto param = [&](const Token& x) -> int {
          if (x.kind != TokenKind::Identifier) return -1;
          for (size_t p = 0; p < m.params.size(); ++p)
            if (m.params[p] == x.text) return int(p);
          return -1;
        };
        if (b.Is("#") && k + 1 < m.body.size() && param(m.body[k + 1]) >= 0) {
          std::string s;
          for (const Token& a : args[size_t(param(m.body[k + 1]))]) s += (s.empty() ? "" : " ") + a.text;
          Token st = b;
          st.kind = TokenKind::String;
          st.text = "\"" + s + "\"";
          body.push_back(st);
          ++k;
          continue;
        }
        int p = param(b);
        bool pasted = (k + 1 < m.body.size() && m.body[k + 1].Is("##")) || (k > 0 && m.body[k - 1].Is("##"));
        if (p >= 0) {
          if (pasted) {
            for (const Token& a : args[size_t(p)]) body.push_back(a);
          } else {
            auto expanded = Expand(args[size_t(p)], disabled, depth + 1);
            body.insert(body.end(), expanded.begin(), expanded.end());
          }
          continue;
        }
        body.push_back(b);
      }
      i = j;
    }
    // Token pasting.
    for (size_t k = 0; k < body.size(); ++k) {
      if (body[k].Is("##") && k > 0 && k + 1 < body.size()) {
        Token merged = body[k - 1];
        merged.text += body[k + 1].text;
        if (merged.kind == TokenKind::Punct && body[k + 1].kind == TokenKind::Identifier) merged.kind = TokenKind::Identifier;
        body[k - 1] = merged;
        body.erase(body.begin() + long(k), body.begin() + long(k + 2));
        --k;
      }
    }
    for (Token& b : body) {
      b.loc = t.loc;  // fxc reports expanded code at the invocation
      b.startOfLine = false;
    }
    disabled.push_back(t.text);
    auto expanded = Expand(body, disabled, depth + 1);
    disabled.pop_back();
    if (!expanded.empty()) expanded[0].spaceBefore = t.spaceBefore;
    out.insert(out.end(), expanded.begin(), expanded.end());
    if (expansionOverflow_) return out;
  }
  return out;
}

namespace {

struct CondParser {
  static constexpr int kMaxDepth = 256;  // parentheses, unary operators and ?: in one #if (X1511 past it)
  const std::vector<Token>& t;
  size_t i = 0;
  bool error = false;
  bool tooDeep = false;
  int depth = 0;
  std::string message;

  struct Level {
    CondParser& p;
    explicit Level(CondParser& parser) : p(parser) {
      if (++p.depth > kMaxDepth && !p.error) {
        p.error = p.tooDeep = true;
        p.message = fmt::format("#if expression nested too deeply (more than {} levels)", kMaxDepth);
      }
    }
    ~Level() { --p.depth; }
  };

  const Token* Peek() { return i < t.size() ? &t[i] : nullptr; }
  bool Accept(const char* p) {
    if (i < t.size() && t[i].Is(p)) {
      ++i;
      return true;
    }
    return false;
  }
  long long Primary() {
    Level level(*this);
    if (error) return 0;
    const Token* k = Peek();
    if (!k) {
      error = true;
      message = "expected a value in #if expression";
      return 0;
    }
    if (Accept("(")) {
      long long v = Expr(0);
      if (!error && !Accept(")")) {
        error = true;
        message = "missing ')' in #if expression";
      }
      return v;
    }
    if (Accept("!")) return !Primary();
    if (Accept("-")) return -Primary();
    if (Accept("+")) return Primary();
    if (Accept("~")) return ~Primary();
    ++i;
    if (k->kind == TokenKind::IntLit) return std::strtoll(k->text.c_str(), nullptr, 0);
    if (k->kind == TokenKind::Identifier) return k->text == "true" ? 1 : 0;
    error = true;
    message = fmt::format("invalid token '{}' in #if expression", k->text);
    return 0;
  }
  static int Prec(const std::string& op) {
    static const std::pair<const char*, int> kTable[] = {{"||", 1}, {"&&", 2}, {"|", 3},  {"^", 4},  {"&", 5},
                                                         {"==", 6}, {"!=", 6}, {"<", 7},  {">", 7},  {"<=", 7},
                                                         {">=", 7}, {"<<", 8}, {">>", 8}, {"+", 9},  {"-", 9},
                                                         {"*", 10}, {"/", 10}, {"%", 10}};
    for (auto& [o, p] : kTable)
      if (op == o) return p;
    return -1;
  }
  long long Expr(int minPrec) {
    Level level(*this);
    if (error) return 0;
    long long lhs = Primary();
    while (!error) {
      const Token* k = Peek();
      if (!k || k->kind != TokenKind::Punct) break;
      if (k->text == "?" && minPrec == 0) {
        ++i;
        long long a = Expr(0);
        if (!Accept(":")) {
          error = true;
          message = "missing ':' in #if expression";
          return 0;
        }
        long long b = Expr(0);
        return lhs ? a : b;
      }
      int p = Prec(k->text);
      if (p < 0 || p <= minPrec - 1 || p < minPrec) break;
      std::string op = k->text;
      ++i;
      long long rhs = Expr(p + 1);
      if ((op == "/" || op == "%") && rhs == 0) {
        error = true;
        message = "division by zero in #if expression";
        return 0;
      }
      if (op == "||") lhs = lhs || rhs;
      else if (op == "&&") lhs = lhs && rhs;
      else if (op == "|") lhs |= rhs;
      else if (op == "^") lhs ^= rhs;
      else if (op == "&") lhs &= rhs;
      else if (op == "==") lhs = lhs == rhs;
      else if (op == "!=") lhs = lhs != rhs;
      else if (op == "<") lhs = lhs < rhs;
      else if (op == ">") lhs = lhs > rhs;
      else if (op == "<=") lhs = lhs <= rhs;
      else if (op == ">=") lhs = lhs >= rhs;
      else if (op == "<<") lhs = (rhs >= 0 && rhs < 63) ? (long long)((unsigned long long)lhs << rhs) : 0;
      else if (op == ">>") lhs = (rhs >= 0 && rhs < 63) ? lhs >> rhs : 0;
      else if (op == "+") lhs = (long long)((unsigned long long)lhs + (unsigned long long)rhs);
      else if (op == "-") lhs = (long long)((unsigned long long)lhs - (unsigned long long)rhs);
      else if (op == "*") lhs = (long long)((unsigned long long)lhs * (unsigned long long)rhs);
      else if (op == "/") lhs = (lhs == LLONG_MIN && rhs == -1) ? lhs : lhs / rhs;
      else if (op == "%") lhs = (rhs == -1) ? 0 : lhs % rhs;
    }
    return lhs;
  }
};

}  // namespace

bool Preprocessor::EvalCondition(std::vector<Token> line, const SourceLoc& loc) {
  // Resolve defined X / defined(X) before expansion.
  std::vector<Token> resolved;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i].kind == TokenKind::Identifier && line[i].text == "defined") {
      size_t j = i + 1;
      bool paren = j < line.size() && line[j].Is("(");
      if (paren) ++j;
      if (j >= line.size() || line[j].kind != TokenKind::Identifier) {
        diags_.Error(loc, 1009, "'defined' requires an identifier");
        return false;
      }
      Token v = line[j];
      v.kind = TokenKind::IntLit;
      v.text = macros_.count(line[j].text) ? "1" : "0";
      resolved.push_back(v);
      i = j + (paren ? 1 : 0);
      if (paren && (i >= line.size() || !line[i].Is(")"))) {
        diags_.Error(loc, 1009, "missing ')' after 'defined'");
        return false;
      }
      continue;
    }
    resolved.push_back(line[i]);
  }
  std::vector<std::string> disabled;
  auto expanded = Expand(resolved, disabled, 0);
  if (expanded.empty()) {
    diags_.Error(loc, 1009, "#if with no expression");
    return false;
  }
  CondParser p{expanded};
  long long v = p.Expr(0);
  if (!p.error && p.i < expanded.size()) {
    p.error = true;
    p.message = fmt::format("unexpected token '{}' in #if expression", expanded[p.i].text);
  }
  if (p.error) {
    diags_.Error(loc, p.tooDeep ? 1511 : 1009, p.message);
    return false;
  }
  return v != 0;
}

std::string Preprocessor::ToText(const std::vector<Token>& tokens, const SourceManager& sm) {
  std::string out;
  auto quoted = [&](uint32_t file) {
    std::string q = "\"";
    for (char c : sm.Name(file)) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  };
  uint32_t line = 0, file = UINT32_MAX;
  for (const Token& t : tokens) {
    if (t.kind == TokenKind::End) break;
    if (t.kind == TokenKind::Pragma) {
      out += "\n#pragma pack_matrix(" + t.text + ")\n";
      continue;
    }
    if (t.loc.file != file || t.loc.line != line) {
      if (!out.empty()) out += "\n";
      if (t.loc.file != file) out += fmt::format("#line {} {}\n", t.loc.line, quoted(t.loc.file));
      else if (t.loc.line < line || t.loc.line > line + 8) out += fmt::format("#line {}\n", t.loc.line);
      else
        for (uint32_t l = line + 1; l < t.loc.line; ++l) out += "\n";
      file = t.loc.file;
      line = t.loc.line;
    } else if (t.spaceBefore) {
      out += " ";
    }
    out += t.text;
  }
  out += "\n";
  return out;
}

}  // namespace hlslc

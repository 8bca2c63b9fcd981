#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "compiler/pp/token.h"

namespace hlslc {

namespace {

// ASCII classes (the "C" locale's isalpha/isalnum/isdigit/isxdigit, which is the only locale hlslc runs in), as
// inline tests rather than a libc call per character.
// One table lookup per character in the scan loops: bit 1 identifier character, 2 identifier start, 4 blank
// (space, \t, \r, \f, \v; not \n), 8 decimal digit, 16 hex digit, 32 a one-character punctuator, 64 a number
// suffix (f F h H l L).
constexpr std::array<uint8_t, 256> kClass = [] {
  std::array<uint8_t, 256> t{};
  for (int c = 'a'; c <= 'z'; ++c) t[size_t(c)] |= 1 | 2;
  for (int c = 'A'; c <= 'Z'; ++c) t[size_t(c)] |= 1 | 2;
  t[size_t('_')] |= 1 | 2;
  for (int c = '0'; c <= '9'; ++c) t[size_t(c)] |= 1 | 8 | 16;
  for (int c = 'a'; c <= 'f'; ++c) t[size_t(c)] |= 16;
  for (int c = 'A'; c <= 'F'; ++c) t[size_t(c)] |= 16;
  for (char c : {' ', '\t', '\r', '\f', '\v'}) t[size_t(uint8_t(c))] |= 4;
  for (const char* p = "+-*/%<>=!&|^~?:;,.()[]{}#@"; *p; ++p) t[size_t(uint8_t(*p))] |= 32;
  for (const char* p = "fFhHlL"; *p; ++p) t[size_t(uint8_t(*p))] |= 64;
  t[0] |= 32 | 64;  // as std::strchr(set, c) tested before: it finds '\0' (the set's terminator) in every set
  return t;
}();
bool Is(char c, uint8_t bits) { return (kClass[uint8_t(c)] & bits) != 0; }
bool IsDigit(char c) { return Is(c, 8); }
bool IsXDigit(char c) { return Is(c, 16); }
bool IdentStart(char c) { return Is(c, 2); }
bool IdentChar(char c) { return Is(c, 1); }
bool IsBlank(char c) { return Is(c, 4); }

// Length of the longest multi-character punctuator at text[i] (1 if none): "<<=", ">>=", "...", "##", "<<", ">>",
// "<=", ">=", "==", "!=", "&&", "||", "++", "--", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "::", "->".
size_t PunctLen(const std::string& text, size_t i) {
  char c = text[i];
  char d = i + 1 < text.size() ? text[i + 1] : '\0';
  char e = i + 2 < text.size() ? text[i + 2] : '\0';
  switch (c) {
    case '<':
    case '>':
      if (d == c) return e == '=' ? 3 : 2;
      return d == '=' ? 2 : 1;
    case '.': return d == '.' && e == '.' ? 3 : 1;
    case '#': return d == '#' ? 2 : 1;
    case ':': return d == ':' ? 2 : 1;
    case '&':
    case '|':
    case '+': return d == c || d == '=' ? 2 : 1;
    case '-': return d == '-' || d == '=' || d == '>' ? 2 : 1;
    case '=':
    case '!':
    case '*':
    case '/':
    case '%':
    case '^': return d == '=' ? 2 : 1;
    default: return 1;
  }
}

}  // namespace

std::vector<Token> Lex(const std::string& src, uint32_t fileId, DiagEngine& diags) {
  // Remove backslash-newline first, remembering where physical lines start so locations stay physical.
  // One pass, writing into buffers sized once (the text can only shrink). A source without a backslash has no
  // splice: it is lexed in place, and locations come from the line counted as the scan goes (no tables).
  const bool anySplice = std::memchr(src.data(), '\\', src.size()) != nullptr;
  // A UTF-8 byte-order mark (Visual Studio writes one) is not part of the text; columns count from after it.
  const size_t bom = src.size() >= 3 && src.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::string spliced;
  std::vector<uint32_t> lineOf, colOf;
  if (anySplice) {
    spliced.assign(src.size(), '\0');
    lineOf.resize(src.size() + 1);
    colOf.resize(src.size() + 1);
    size_t n = 0;
    uint32_t line = 1, col = 1;
    for (size_t i = bom; i < src.size(); ++i) {
      if (src[i] == '\\' && (i + 1 < src.size()) && (src[i + 1] == '\n' || (src[i + 1] == '\r' && i + 2 < src.size() && src[i + 2] == '\n'))) {
        i += src[i + 1] == '\r' ? 2 : 1;
        ++line;
        col = 1;
        continue;
      }
      spliced[n] = src[i];
      lineOf[n] = line;
      colOf[n] = col;
      ++n;
      if (src[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    spliced.resize(n);
    lineOf[n] = line;
    colOf[n] = col;
    lineOf.resize(n + 1);
    colOf.resize(n + 1);
  }
  const std::string& text = anySplice ? spliced : src;
  // Without a splice: the physical line of the scan position and the index its line starts at (every '\n' before
  // the position has been counted; tokens never span lines).
  uint32_t curLine = 1;
  size_t curLineStart = anySplice ? 0 : bom;
  auto newline = [&](size_t at) {
    ++curLine;
    curLineStart = at + 1;
  };

  std::vector<Token> out;
  // About one token per 4-8 bytes of shader text: usually no regrowth (capped: a file of comments reserves little).
  out.reserve(std::min<size_t>(text.size() / 4 + 16, 65536));
  bool sol = true, space = false;
  size_t i = anySplice ? 0 : bom;
  auto locAt = [&](size_t a, size_t b) {
    SourceLoc l;
    l.file = l.physFile = fileId;
    if (!anySplice) {  // a and b - 1 are on the current line
      l.line = l.physLine = curLine;
      l.col = uint32_t(a - curLineStart + 1);
      l.endCol = b > a ? uint32_t(b - 1 - curLineStart + 1) : l.col;
      return l;
    }
    l.line = l.physLine = lineOf[a];
    l.col = colOf[a];
    l.endCol = (b > a && lineOf[b - 1] == lineOf[a]) ? colOf[b - 1] : colOf[a];
    return l;
  };
  while (i < text.size()) {
    char c = text[i];
    if (c == '\n') {
      sol = true;
      space = false;
      newline(i);
      ++i;
      continue;
    }
    if (IsBlank(c)) {
      space = true;
      ++i;
      while (i < text.size() && IsBlank(text[i])) ++i;
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      const void* nl = std::memchr(text.data() + i, '\n', text.size() - i);
      i = nl ? size_t(static_cast<const char*>(nl) - text.data()) : text.size();
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      size_t start = i;
      const SourceLoc startLoc = locAt(start, start + 2);
      i += 2;
      while (i + 1 < text.size() && !(text[i] == '*' && text[i + 1] == '/')) {
        if (text[i] == '\n') newline(i);
        ++i;
      }
      if (i + 1 >= text.size()) {
        if (i < text.size() && text[i] == '\n') newline(i);  // the last character, never reached by the scan
        diags.Error(startLoc, 1004, "unexpected end of file in comment");
        i = text.size();
        break;
      }
      i += 2;
      space = true;
      continue;
    }
    // The token is built in place at the end of the list (no temporary to move in and destroy); an unexpected
    // character pops it again.
    Token& t = out.emplace_back();
    t.startOfLine = sol;
    t.spaceBefore = space;
    sol = false;
    space = false;
    size_t start = i;
    if (IdentStart(c)) {
      while (i < text.size() && IdentChar(text[i])) ++i;
      t.kind = TokenKind::Identifier;
    } else if (IsDigit(c) || (c == '.' && i + 1 < text.size() && IsDigit(text[i + 1]))) {
      bool isFloat = false;
      if (c == '0' && i + 1 < text.size() && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
        i += 2;
        while (i < text.size() && IsXDigit(text[i])) ++i;
      } else {
        while (i < text.size() && IsDigit(text[i])) ++i;
        if (i < text.size() && text[i] == '.') {
          isFloat = true;
          ++i;
          while (i < text.size() && IsDigit(text[i])) ++i;
        }
        if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
          size_t j = i + 1;
          if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
          if (j < text.size() && IsDigit(text[j])) {
            isFloat = true;
            i = j;
            while (i < text.size() && IsDigit(text[i])) ++i;
          }
        }
      }
      if (i < text.size() && Is(text[i], 64)) {
        if (text[i] == 'f' || text[i] == 'F' || text[i] == 'h' || text[i] == 'H') isFloat = true;
        ++i;
      } else if (i < text.size() && (text[i] == 'u' || text[i] == 'U')) {
        ++i;
      }
      t.kind = isFloat ? TokenKind::FloatLit : TokenKind::IntLit;
    } else if (c == '<' && out.size() >= 3 && out[out.size() - 2].text == "include" && out[out.size() - 3].Is("#") &&
               out[out.size() - 3].startOfLine) {
      // #include <dir\file.fxh>: a header name, taken whole (backslashes and all) up to '>' on the line
      size_t close = i + 1;
      while (close < text.size() && text[close] != '>' && text[close] != '\n') ++close;
      if (close < text.size() && text[close] == '>') {
        i = close + 1;
        t.kind = TokenKind::String;
      } else {
        t.kind = TokenKind::Punct;
        ++i;
      }
    } else if (c == '"') {
      ++i;
      while (i < text.size() && text[i] != '"' && text[i] != '\n') {
        if (text[i] == '\\' && i + 1 < text.size()) ++i;
        ++i;
      }
      if (i >= text.size() || text[i] != '"') {
        diags.Error(locAt(start, i), 1005, "newline in string constant");
      } else {
        ++i;
      }
      t.kind = TokenKind::String;
    } else {
      t.kind = TokenKind::Punct;
      size_t len = PunctLen(text, i);
      if (len == 1 && !Is(c, 32)) {
        out.pop_back();
        diags.Error(locAt(i, i + 1), 3000, std::string("syntax error: unexpected character '") + c + "'");
        ++i;
        continue;
      }
      i += len;
    }
    t.text.assign(text.data() + start, i - start);
    t.loc = locAt(start, i);
  }
  Token end;
  end.kind = TokenKind::End;
  end.startOfLine = true;
  end.loc = locAt(text.size(), text.size());
  out.push_back(end);
  return out;
}

}  // namespace hlslc

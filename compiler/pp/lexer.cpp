#include <cctype>
#include <cstring>

#include "compiler/pp/token.h"

namespace hlslc {

namespace {

bool IdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

constexpr const char* kPuncts[] = {"<<=", ">>=", "...", "##", "<<", ">>", "<=", ">=", "==", "!=", "&&", "||", "++",
                                   "--", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "::", "->"};

}  // namespace

std::vector<Token> Lex(const std::string& src, uint32_t fileId, DiagEngine& diags) {
  // Remove backslash-newline first, remembering where physical lines start so locations stay physical.
  std::string text;
  std::vector<uint32_t> lineOf, colOf;
  text.reserve(src.size());
  uint32_t line = 1, col = 1;
  for (size_t i = 0; i < src.size(); ++i) {
    if (src[i] == '\\' && (i + 1 < src.size()) && (src[i + 1] == '\n' || (src[i + 1] == '\r' && i + 2 < src.size() && src[i + 2] == '\n'))) {
      i += src[i + 1] == '\r' ? 2 : 1;
      ++line;
      col = 1;
      continue;
    }
    text.push_back(src[i]);
    lineOf.push_back(line);
    colOf.push_back(col);
    if (src[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  lineOf.push_back(line);
  colOf.push_back(col);

  std::vector<Token> out;
  bool sol = true, space = false;
  size_t i = 0;
  auto locAt = [&](size_t a, size_t b) {
    SourceLoc l;
    l.file = l.physFile = fileId;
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
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      space = true;
      ++i;
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      size_t start = i;
      i += 2;
      while (i + 1 < text.size() && !(text[i] == '*' && text[i + 1] == '/')) ++i;
      if (i + 1 >= text.size()) {
        diags.Error(locAt(start, start + 2), 1004, "unexpected end of file in comment");
        i = text.size();
        break;
      }
      i += 2;
      space = true;
      continue;
    }
    Token t;
    t.startOfLine = sol;
    t.spaceBefore = space;
    sol = false;
    space = false;
    size_t start = i;
    if (IdentStart(c)) {
      while (i < text.size() && IdentChar(text[i])) ++i;
      t.kind = TokenKind::Identifier;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               (c == '.' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      bool isFloat = false;
      if (c == '0' && i + 1 < text.size() && (text[i + 1] == 'x' || text[i + 1] == 'X')) {
        i += 2;
        while (i < text.size() && std::isxdigit(static_cast<unsigned char>(text[i]))) ++i;
      } else {
        while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
        if (i < text.size() && text[i] == '.') {
          isFloat = true;
          ++i;
          while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
        }
        if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
          size_t j = i + 1;
          if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
          if (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) {
            isFloat = true;
            i = j;
            while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
          }
        }
      }
      if (i < text.size() && std::strchr("fFhHlL", text[i])) {
        if (text[i] == 'f' || text[i] == 'F' || text[i] == 'h' || text[i] == 'H') isFloat = true;
        ++i;
      } else if (i < text.size() && (text[i] == 'u' || text[i] == 'U')) {
        ++i;
      }
      t.kind = isFloat ? TokenKind::FloatLit : TokenKind::IntLit;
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
      size_t len = 1;
      for (const char* p : kPuncts) {
        size_t n = std::strlen(p);
        if (text.compare(i, n, p) == 0) {
          len = n;
          break;
        }
      }
      if (len == 1 && !std::strchr("+-*/%<>=!&|^~?:;,.()[]{}#@", c)) {
        diags.Error(locAt(i, i + 1), 3000, std::string("syntax error: unexpected character '") + c + "'");
        ++i;
        continue;
      }
      i += len;
    }
    t.text = text.substr(start, i - start);
    t.loc = locAt(start, i);
    out.push_back(std::move(t));
  }
  Token end;
  end.kind = TokenKind::End;
  end.startOfLine = true;
  end.loc = locAt(text.size(), text.size());
  out.push_back(end);
  return out;
}

}  // namespace hlslc

#pragma once
#include <string>
#include <vector>

#include "compiler/support/diag.h"

namespace hlslc {

enum class TokenKind { Identifier, IntLit, FloatLit, String, Punct, Pragma, End };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string text;
  SourceLoc loc;
  bool startOfLine = false;
  bool spaceBefore = false;
  // text == p, without strlen: the parser asks this of nearly every token. Always inlined, so that a call with a
  // literal compares against its known characters (out of line it was a tenth of the parser's instructions).
  [[gnu::always_inline]] bool Is(const char* p) const {
    if (kind != TokenKind::Punct && kind != TokenKind::Identifier) return false;
    size_t n = text.size();
    for (size_t i = 0; i < n; ++i)
      if (p[i] == '\0' || p[i] != text[i]) return false;
    return p[n] == '\0';
  }
};

// Splits one file into tokens. Comments and backslash-newlines are removed; a lone invalid character is reported.
std::vector<Token> Lex(const std::string& text, uint32_t fileId, DiagEngine& diags);

}  // namespace hlslc

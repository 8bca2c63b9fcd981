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
  bool Is(const char* p) const { return (kind == TokenKind::Punct || kind == TokenKind::Identifier) && text == p; }
};

// Splits one file into tokens. Comments and backslash-newlines are removed; a lone invalid character is reported.
std::vector<Token> Lex(const std::string& text, uint32_t fileId, DiagEngine& diags);

}  // namespace hlslc

// Token-level C preprocessor with fxc's directives: #define (object- and function-like, # and ##), #undef,
// #include "..." / <...>, #if/#ifdef/#ifndef/#elif/#else/#endif with defined(), #line, #error, #pragma.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "compiler/pp/token.h"

namespace hlslc {

struct PreprocessOptions {
  std::vector<std::string> includeDirs;
  std::vector<std::pair<std::string, std::string>> defines;  // /D name=value
  // Reads a file; returns nullopt when it cannot be opened. Injected so tests need no file system.
  std::function<std::optional<std::string>(const std::string&)> readFile;
  // /Vi: every #include as it is resolved, one line each ("file(line): #include "x.fxh" -> dir/x.fxh").
  std::string* includeTrace = nullptr;
  // Every included file as it was opened (the resolved path), in order, each once: for depfiles (-MD).
  std::vector<std::string>* includedFiles = nullptr;
};

class Preprocessor {
 public:
  Preprocessor(SourceManager& sm, DiagEngine& diags, PreprocessOptions options);
  // Preprocesses the main file (already read). Pragmas that matter to the parser (pack_matrix) stay in the
  // stream as TokenKind::Pragma tokens.
  std::vector<Token> Run(const std::string& path, const std::string& text);
  // /P output: the tokens as text, with `#line N "file"` where the file changes and `#line N` where lines jump.
  static std::string ToText(const std::vector<Token>& tokens, const SourceManager& sm);

 private:
  struct Macro {
    bool functionLike = false;
    bool variadic = false;
    std::vector<std::string> params;
    std::vector<Token> body;
  };
  struct Cond {
    bool active;     // this branch is being emitted
    bool taken;      // some branch of this #if was taken
    bool parentActive;
    bool sawElse;
  };

  void ProcessFile(const std::string& path, const std::string& text, int depth);
  void Directive(std::vector<Token>& line, const std::string& path, int depth, std::vector<Cond>& conds);
  std::vector<Token> Expand(const std::vector<Token>& in, std::vector<std::string>& disabled, int depth);
  bool EvalCondition(std::vector<Token> line, const SourceLoc& loc);
  void Emit(Token t);

  SourceManager& sm_;
  DiagEngine& diags_;
  PreprocessOptions options_;
  std::map<std::string, Macro> macros_;
  std::vector<std::string> includeStack_;
  std::vector<Token> out_;
  // #line mapping of the file being processed
  uint32_t presumedFile_ = 0;
  int lineDelta_ = 0;
  size_t expansions_ = 0;
  size_t expansionWork_ = 0;
  bool expansionOverflow_ = false;
};

}  // namespace hlslc

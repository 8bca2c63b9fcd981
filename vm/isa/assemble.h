// Microsoft shader-assembly text (as in fxc listings) -> Program. Comments (// and ;) are ignored.
#pragma once
#include <optional>
#include <string>

#include "vm/isa/isa.h"

namespace hlslc::isa {

struct AsmError {
  int line = 0;
  std::string message;
};

std::optional<Program> Assemble(const std::string& text, AsmError& error);

}  // namespace hlslc::isa

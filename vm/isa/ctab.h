// Reading the constant table (D3DXSHADER_CONSTANTTABLE in a 'CTAB' comment block) of any bytecode.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vm/isa/isa.h"

namespace hlslc::isa {

struct ConstantInfo {
  std::string name;
  int registerSet = 2;  // 0 bool, 1 int4, 2 float4, 3 sampler
  int registerIndex = 0, registerCount = 0;
  int cls = 1;          // 0 scalar, 1 vector, 2 matrix rows, 3 matrix columns, 4 object, 5 struct
  int type = 3;         // 1 bool, 2 int, 3 float, 10-14 samplers
  int rows = 1, columns = 1, elements = 1;
};

// Parses the first CTAB comment of the program; nullopt when there is none or it is malformed (every offset
// is bounds-checked).
std::optional<std::vector<ConstantInfo>> ReadConstantTable(const Program& program);

}  // namespace hlslc::isa

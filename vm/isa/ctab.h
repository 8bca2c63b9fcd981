// Reading the constant table (D3DXSHADER_CONSTANTTABLE in a 'CTAB' comment block) of any bytecode.
//
// Layout (little-endian, offsets relative to the table, i.e. the byte after the 'CTAB' tag):
//   D3DXSHADER_CONSTANTTABLE  28 bytes: Size, Creator (string offset), Version, Constants, ConstantInfo
//                             (offset), Flags, Target (string offset)
//   D3DXSHADER_CONSTANTINFO   20 bytes each: Name, RegisterSet (u16), RegisterIndex (u16), RegisterCount (u16),
//                             Reserved (u16), TypeInfo (offset), DefaultValue (offset of floats, 0 = none)
//   D3DXSHADER_TYPEINFO       16 bytes: Class, Type, Rows, Columns, Elements, StructMembers (u16 each),
//                             StructMemberInfo (offset)
//   D3DXSHADER_STRUCTMEMBERINFO 8 bytes each: Name, TypeInfo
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
  int type = 3;         // D3DXPARAMETER_TYPE: 0 void, 1 bool, 2 int, 3 float, 4 string, 5-9 textures, 10-14 samplers
  int rows = 1, columns = 1, elements = 1;
  std::vector<ConstantInfo> members;  // cls 5: the struct members (name and type; no registers)
  std::vector<float> defaultValue;    // the DefaultValue floats (registerCount * 4 of them), empty when none
};

struct ConstantTable {
  std::string creator, target;  // "Microsoft (R) HLSL Shader Compiler 9.29.952.3111", "vs_2_0"
  uint32_t version = 0;         // the version token the table was written for
  uint32_t flags = 0;
  std::vector<ConstantInfo> constants;
};

// Struct types nest at most this deep in a table we read (deeper is reported as malformed: it bounds the work
// on a table whose member types point back at themselves).
constexpr int kMaxTypeDepth = 16;
// At most this many type descriptions (constants and all their members) are read from one table.
constexpr size_t kMaxTypes = 65536;
// The strings read from one table (names, creator, target) are at most this long in all.
constexpr size_t kMaxStringBytes = size_t(1) << 20;

// Parses the first CTAB comment of the program. nullopt with `error` empty when there is none; nullopt with
// `error` set when it is malformed (every offset and count is bounds-checked; strings must end inside the table).
std::optional<ConstantTable> ReadConstantTable(const Program& program, std::string& error);
// The constants only; nullopt when there is no table or it is malformed.
std::optional<std::vector<ConstantInfo>> ReadConstantTable(const Program& program);

}  // namespace hlslc::isa

#include "vm/isa/ctab.h"

#include <fmt/format.h>

#include <cstring>

namespace hlslc::isa {

namespace {

constexpr uint32_t kCtabTag = 0x42415443u;  // 'CTAB'

// Bounds-checked little-endian reads over the table; the first failure is kept in `error`.
struct Reader {
  const uint8_t* b;
  size_t size;
  std::string error;
  size_t types = 0;  // type descriptions read so far: members may share types, so the tree can be far larger
                     // than the table; kMaxTypes bounds the work
  size_t stringBytes = 0;  // likewise for strings: many names may point at one long string

  bool Fail(std::string message) {
    if (error.empty()) error = std::move(message);
    return false;
  }
  uint32_t U32(size_t at) {
    if (at > size || size - at < 4) {
      Fail(fmt::format("offset {} is outside the table ({} bytes)", at, size));
      return 0;
    }
    uint32_t v;
    std::memcpy(&v, b + at, 4);
    return v;
  }
  uint16_t U16(size_t at) {
    if (at > size || size - at < 2) {
      Fail(fmt::format("offset {} is outside the table ({} bytes)", at, size));
      return 0;
    }
    uint16_t v;
    std::memcpy(&v, b + at, 2);
    return v;
  }
  std::string Str(size_t at) {
    std::string s;
    if (at >= size) {
      Fail(fmt::format("string offset {} is outside the table ({} bytes)", at, size));
      return s;
    }
    size_t end = at;
    while (end < size && b[end] && stringBytes < kMaxStringBytes) {
      ++end;
      ++stringBytes;
    }
    if (stringBytes >= kMaxStringBytes) {
      Fail(fmt::format("the strings of the table are longer than {} bytes in all", kMaxStringBytes));
      return s;
    }
    if (end >= size) {
      Fail(fmt::format("string at offset {} does not end inside the table", at));
      return s;
    }
    return std::string(reinterpret_cast<const char*>(b + at), end - at);
  }
  // D3DXSHADER_TYPEINFO at `at` into c (class, type, dimensions, struct members recursively).
  bool Type(size_t at, ConstantInfo& c, int depth) {
    if (depth > kMaxTypeDepth) return Fail(fmt::format("struct types nest deeper than {} levels", kMaxTypeDepth));
    if (++types > kMaxTypes) return Fail(fmt::format("more than {} type descriptions", kMaxTypes));
    c.cls = U16(at);
    c.type = U16(at + 2);
    c.rows = U16(at + 4);
    c.columns = U16(at + 6);
    c.elements = U16(at + 8);
    uint16_t members = U16(at + 10);
    uint32_t memberInfo = U32(at + 12);
    if (!error.empty()) return false;
    if (members == 0) return true;
    if (memberInfo > size || (size - memberInfo) / 8 < members)
      return Fail(fmt::format("{} struct members at offset {} do not fit in the table", members, memberInfo));
    for (uint16_t m = 0; m < members && error.empty(); ++m) {
      ConstantInfo member;
      member.registerCount = 0;
      member.name = Str(U32(memberInfo + 8u * m));
      if (!Type(U32(memberInfo + 8u * m + 4), member, depth + 1)) return false;
      c.members.push_back(std::move(member));
    }
    return error.empty();
  }
};

}  // namespace

std::optional<ConstantTable> ReadConstantTable(const Program& program, std::string& error) {
  error.clear();
  for (const auto& comment : program.comments) {
    if (comment.empty() || comment[0] != kCtabTag) continue;
    Reader r{reinterpret_cast<const uint8_t*>(comment.data() + 1), (comment.size() - 1) * 4, {}};
    ConstantTable table;
    uint32_t headerSize = r.U32(0);
    if (r.error.empty() && headerSize < 28) r.Fail(fmt::format("header size {} is below 28 bytes", headerSize));
    uint32_t creator = r.U32(4);
    table.version = r.U32(8);
    uint32_t count = r.U32(12), info = r.U32(16);
    table.flags = r.U32(20);
    uint32_t target = r.U32(24);
    if (r.error.empty() && (info > r.size || (r.size - info) / 20 < count))
      r.Fail(fmt::format("{} constants at offset {} do not fit in the table ({} bytes)", count, info, r.size));
    if (r.error.empty()) {
      table.creator = creator ? r.Str(creator) : "";
      table.target = target ? r.Str(target) : "";
    }
    for (uint32_t i = 0; i < count && r.error.empty(); ++i) {
      size_t at = size_t(info) + 20 * size_t(i);
      ConstantInfo c;
      c.name = r.Str(r.U32(at));
      c.registerSet = r.U16(at + 4);
      c.registerIndex = r.U16(at + 6);
      c.registerCount = r.U16(at + 8);
      uint32_t type = r.U32(at + 12), def = r.U32(at + 16);
      if (!r.error.empty() || !r.Type(type, c, 0)) break;
      if (def != 0) {
        size_t n = size_t(c.registerCount) * 4;
        if (def > r.size || (r.size - def) / 4 < n) {
          r.Fail(fmt::format("default value of '{}' at offset {} does not fit in the table", c.name, def));
          break;
        }
        c.defaultValue.resize(n);
        if (n) std::memcpy(c.defaultValue.data(), r.b + def, n * 4);
      }
      table.constants.push_back(std::move(c));
    }
    if (!r.error.empty()) {
      error = "malformed constant table: " + r.error;
      return std::nullopt;
    }
    return table;
  }
  return std::nullopt;
}

std::optional<std::vector<ConstantInfo>> ReadConstantTable(const Program& program) {
  std::string error;
  auto t = ReadConstantTable(program, error);
  if (!t) return std::nullopt;
  return std::move(t->constants);
}

}  // namespace hlslc::isa

#include "vm/isa/ctab.h"

#include <cstring>

namespace hlslc::isa {

std::optional<std::vector<ConstantInfo>> ReadConstantTable(const Program& program) {
  for (const auto& comment : program.comments) {
    if (comment.empty() || comment[0] != 0x42415443u) continue;
    const uint8_t* b = reinterpret_cast<const uint8_t*>(comment.data() + 1);
    size_t size = (comment.size() - 1) * 4;
    bool ok = true;
    auto u32 = [&](size_t at) -> uint32_t {
      if (at + 4 > size) {
        ok = false;
        return 0;
      }
      uint32_t v;
      std::memcpy(&v, b + at, 4);
      return v;
    };
    auto u16 = [&](size_t at) -> uint16_t {
      if (at + 2 > size) {
        ok = false;
        return 0;
      }
      uint16_t v;
      std::memcpy(&v, b + at, 2);
      return v;
    };
    auto str = [&](size_t at) {
      std::string s;
      while (at < size && b[at]) s += char(b[at++]);
      if (at >= size) ok = false;
      return s;
    };
    uint32_t count = u32(12), info = u32(16);
    if (!ok || count > 65536) return std::nullopt;
    std::vector<ConstantInfo> out;
    for (uint32_t i = 0; i < count && ok; ++i) {
      size_t at = size_t(info) + 20 * i;
      ConstantInfo c;
      c.name = str(u32(at));
      c.registerSet = u16(at + 4);
      c.registerIndex = u16(at + 6);
      c.registerCount = u16(at + 8);
      size_t t = u32(at + 12);
      c.cls = u16(t);
      c.type = u16(t + 2);
      c.rows = u16(t + 4);
      c.columns = u16(t + 6);
      c.elements = u16(t + 8);
      out.push_back(c);
    }
    if (!ok) return std::nullopt;
    return out;
  }
  return std::nullopt;
}

}  // namespace hlslc::isa

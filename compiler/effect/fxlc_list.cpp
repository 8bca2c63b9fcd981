// The listing of an FXLC expression blob (fxlc.h DisassembleExpression): its inputs from the CTAB, its literals
// from the CLIT, its instructions from the FXLC section. Every count and offset is checked first.
#include <fmt/format.h>

#include <cstring>

#include "compiler/effect/fxlc.h"

namespace hlslc::effect {

namespace {

struct Op {
  uint32_t code, inputs;
  const char* name;
};
// Wine's pres_op_info: opcode, input count, mnemonic.
constexpr Op kOps[] = {
    {0x000, 0, "nop"}, {0x100, 1, "mov"}, {0x101, 1, "neg"}, {0x103, 1, "rcp"}, {0x104, 1, "frc"},
    {0x105, 1, "exp"}, {0x106, 1, "log"}, {0x107, 1, "rsq"}, {0x108, 1, "sin"}, {0x109, 1, "cos"},
    {0x10a, 1, "asin"}, {0x10b, 1, "acos"}, {0x10c, 1, "atan"}, {0x200, 2, "min"}, {0x201, 2, "max"},
    {0x202, 2, "lt"}, {0x203, 2, "ge"}, {0x204, 2, "add"}, {0x205, 2, "mul"}, {0x206, 2, "atan2"},
    {0x208, 2, "div"}, {0x300, 3, "cmp"}, {0x500, 2, "dot"}, {0x70e, 6, "dotswiz"}, {0x70e, 8, "dotswiz"},
};

class Lister {
 public:
  explicit Lister(std::span<const uint32_t> w) : w_(w) {}

  std::optional<std::string> Run(std::string& error) {
    if (w_.empty() || (w_[0] >> 16) != 0x4658u)
      return Fail(error, 0, fmt::format("version token 0x{:08X} is not an expression (0x4658....)", w_.empty() ? 0 : w_[0]));
    size_t at = 1;
    size_t ctab = 0, ctabSize = 0, clit = 0, clitSize = 0, fxlc = 0, fxlcSize = 0;
    while (at < w_.size() && (w_[at] & 0xFFFFu) == 0xFFFEu) {
      size_t n = w_[at] >> 16;
      if (n == 0 || at + 1 + n > w_.size()) return Fail(error, at, fmt::format("a comment of {} dwords past the end", n));
      uint32_t tag = w_[at + 1];
      if (tag == 0x42415443u) ctab = at + 2, ctabSize = n - 1;
      if (tag == 0x54494C43u) clit = at + 2, clitSize = n - 1;
      if (tag == 0x434C5846u) fxlc = at + 2, fxlcSize = n - 1;
      at += 1 + n;
    }
    if (at + 1 != w_.size() || w_[at] != 0x0000FFFFu) return Fail(error, at, "no end token after the sections");
    if (!fxlc) return Fail(error, 1, "no FXLC section");
    std::string out;
    if (ctab && !Inputs(ctab, ctabSize, out, error)) return std::nullopt;
    if (clit) {
      if (clitSize < 1 || uint64_t(w_[clit]) * 2 > clitSize - 1)
        return Fail(error, clit, "the literal count runs past the CLIT section");
      for (uint32_t i = 0; i < w_[clit]; ++i) {
        double d;
        std::memcpy(&d, &w_[clit + 1 + 2 * i], 8);
        lits_.push_back(d);
      }
    }
    if (fxlcSize < 1) return Fail(error, fxlc, "an empty FXLC section");
    uint32_t count = w_[fxlc];
    if (uint64_t(count) * 4 > fxlcSize) return Fail(error, fxlc, fmt::format("{} instructions in {} dwords", count, fxlcSize));
    out += fmt::format("    // {} instruction{}\n", count, count == 1 ? "" : "s");
    size_t p = fxlc + 1, end = fxlc + fxlcSize;
    for (uint32_t i = 0; i < count; ++i)
      if (!Instruction(p, end, out, error)) return std::nullopt;
    if (p != end) return Fail(error, p, "dwords after the last instruction");
    return out;
  }

 private:
  std::nullopt_t Fail(std::string& error, size_t at, const std::string& what) {
    error = fmt::format("dword {}: {}", at, what);
    return std::nullopt;
  }

  // The CTAB's constant names and registers: "// input Ref: c0 (1 register)".
  bool Inputs(size_t at, size_t dwords, std::string& out, std::string& error) {
    const uint8_t* base = reinterpret_cast<const uint8_t*>(w_.data() + at);
    size_t size = dwords * 4;
    auto u32 = [&](size_t o) {
      uint32_t v;
      std::memcpy(&v, base + o, 4);
      return v;
    };
    auto u16 = [&](size_t o) { return uint32_t(base[o]) | uint32_t(base[o + 1]) << 8; };
    if (size < 28) return Fail(error, at, "a CTAB shorter than its header"), false;
    uint32_t n = u32(12), info = u32(16);
    if (info > size || uint64_t(n) * 20 > size - info) return Fail(error, at, fmt::format("{} CTAB constants past the table", n)), false;
    for (uint32_t i = 0; i < n; ++i) {
      size_t c = info + 20 * i;
      uint32_t name = u32(c);
      if (name >= size || !std::memchr(base + name, 0, size - name))
        return Fail(error, at, "a CTAB name that does not end in the table"), false;
      uint32_t reg = u16(c + 6), regs = u16(c + 8);
      out += fmt::format("    // input {}: c{} ({} register{})\n", reinterpret_cast<const char*>(base + name), reg, regs,
                         regs == 1 ? "" : "s");
    }
    return true;
  }

  bool Operand(size_t& p, size_t end, uint32_t comps, std::string& text, std::string& error) {
    if (p + 3 > end) return Fail(error, p, "an operand past the FXLC section"), false;
    if (w_[p] > 1) return Fail(error, p, fmt::format("relative addressing flag {}", w_[p])), false;
    std::string index;
    if (w_[p] == 1) {
      if (p + 5 > end) return Fail(error, p, "an operand past the FXLC section"), false;
      index = fmt::format("{}{}.{}", Table(w_[p + 1]), w_[p + 2] / 4, "xyzw"[w_[p + 2] % 4]);
      p += 2;
    }
    uint32_t table = w_[p + 1], off = w_[p + 2];
    p += 3;
    if (table == 0 || table == 3 || table > 7) return Fail(error, p - 2, fmt::format("register table {}", table)), false;
    if (table == 1 && index.empty()) {  // literals: their values
      if (uint64_t(off) + comps > lits_.size()) return Fail(error, p - 1, fmt::format("literal {} of {}", off, lits_.size())), false;
      text += "(";
      for (uint32_t i = 0; i < comps; ++i) text += fmt::format("{}{}", i ? ", " : "", lits_[off + i]);
      text += ")";
      return true;
    }
    text += Table(table);
    text += index.empty() ? fmt::format("{}", off / 4) : fmt::format("[{} + {}]", off / 4, index);
    text += ".";
    for (uint32_t i = 0; i < comps; ++i) text += "xyzw"[(off + i) % 4];
    return true;
  }
  static const char* Table(uint32_t t) {
    static const char* kNames[] = {"?", "imm", "c", "?", "oc", "ob", "oi", "r"};
    return t < 8 ? kNames[t] : "?";
  }

  bool Instruction(size_t& p, size_t end, std::string& out, std::string& error) {
    if (p + 2 > end) return Fail(error, p, "an instruction past the FXLC section"), false;
    uint32_t raw = w_[p], inputs = w_[p + 1];
    uint32_t code = (raw & 0x7FF00000u) >> 20, comps = raw & 0xFFFFu;
    bool scalar = raw & 0x80000000u;
    if (comps < 1 || comps > 4) return Fail(error, p, fmt::format("{} components", comps)), false;
    const Op* op = nullptr;
    for (const Op& o : kOps)
      if (o.code == code && o.inputs == inputs) op = &o;
    if (!op) return Fail(error, p, fmt::format("opcode 0x{:03x} with {} inputs", code, inputs)), false;
    p += 2;
    std::string text = fmt::format("    {} ", op->name), outText;
    std::vector<std::string> ins(inputs);
    for (uint32_t i = 0; i < inputs; ++i)
      if (!Operand(p, end, scalar && i == 0 ? 1 : comps, ins[i], error)) return false;
    if (!Operand(p, end, code == 0x500 ? 1 : comps, outText, error)) return false;
    text += outText;
    for (const std::string& s : ins) text += ", " + s;
    out += text + "\n";
    return true;
  }

  std::span<const uint32_t> w_;
  std::vector<double> lits_;
};

}  // namespace

std::optional<std::string> DisassembleExpression(std::span<const uint32_t> blob, std::string& error) {
  Lister l(blob);
  return l.Run(error);
}

}  // namespace hlslc::effect

#include "vm/isa/assemble.h"

#include <fmt/format.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace hlslc::isa {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> SplitOperands(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(Trim(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  if (!Trim(cur).empty()) out.push_back(Trim(cur));
  return out;
}

struct Parser {
  Version v;
  std::string err;

  bool Register(const std::string& text, RegType& type, uint16_t& index) {
    std::string s = Lower(text);
    auto num = [&](size_t from, int add = 0) {
      if (from >= s.size() || !std::isdigit(static_cast<unsigned char>(s[from]))) return false;
      // Register numbers are 11 bits in the token (0..2047); anything longer is an error, not a wrap into the
      // register-type bits.
      if (s.size() - from > 4) return false;
      long n = std::strtol(s.c_str() + from, nullptr, 10) + add;
      if (n < 0 || n > 2047) return false;
      index = uint16_t(n);
      return true;
    };
    if (s == "opos") return type = RegType::RastOut, index = 0, true;
    if (s == "ofog") return type = RegType::RastOut, index = 1, true;
    if (s == "opts") return type = RegType::RastOut, index = 2, true;
    if (s == "odepth") return type = RegType::DepthOut, index = 0, true;
    if (s == "al") return type = RegType::Loop, index = 0, true;
    if (s == "vpos") return type = RegType::MiscType, index = 0, true;
    if (s == "vface") return type = RegType::MiscType, index = 1, true;
    if (s.rfind("od", 0) == 0) return type = RegType::AttrOut, num(2);
    if (s.rfind("ot", 0) == 0) return type = RegType::TexCrdOut, num(2);
    if (s.rfind("oc", 0) == 0) return type = RegType::ColorOut, num(2);
    if (s.rfind("o", 0) == 0) return type = RegType::Output, num(1);
    switch (s.empty() ? 0 : s[0]) {
      case 'r': type = RegType::Temp; return num(1);
      case 'v': type = RegType::Input; return num(1);
      case 'c': {
        type = RegType::Const;
        if (!num(1)) return false;
        if (index >= 2048) {
          type = RegType(int(RegType::Const2) + index / 2048 - 1);
          index = uint16_t(index % 2048);
        }
        return true;
      }
      case 'a': type = RegType::Addr; return num(1);
      case 't': type = RegType::Texture; return num(1);
      case 'i': type = RegType::ConstInt; return num(1);
      case 'b': type = RegType::ConstBool; return num(1);
      case 's': type = RegType::Sampler; return num(1);
      case 'p': type = RegType::Predicate; return num(1);
      case 'l': type = RegType::Label; return num(1);
      default: return false;
    }
  }

  bool Components(const std::string& s, std::vector<int>& out) {
    for (char c : Lower(s)) {
      const char* xyzw = "xyzw";
      const char* rgba = "rgba";
      const char* p = std::strchr(xyzw, c);
      const char* q = std::strchr(rgba, c);
      if (p && *p) out.push_back(int(p - xyzw));
      else if (q && *q) out.push_back(int(q - rgba));
      else return false;
    }
    return !out.empty() && out.size() <= 4;
  }

  bool ParseDst(const std::string& text, Dst& d) {
    std::string s = text;
    size_t dot = s.find('.');
    std::string reg = dot == std::string::npos ? s : s.substr(0, dot);
    if (!Register(reg, d.type, d.index)) {
      err = fmt::format("invalid destination register '{}'", text);
      return false;
    }
    d.mask = 0xF;
    if (dot != std::string::npos) {
      std::vector<int> comps;
      if (!Components(s.substr(dot + 1), comps)) {
        err = fmt::format("invalid write mask '{}'", text);
        return false;
      }
      d.mask = 0;
      int last = -1;
      for (int c : comps) {
        if (c <= last) {
          err = fmt::format("write mask components out of order in '{}'", text);
          return false;
        }
        last = c;
        d.mask |= uint8_t(1 << c);
      }
    }
    return true;
  }

  bool ParseSrc(const std::string& text, Src& s) {
    std::string t = Trim(text);
    bool neg = false, comp = false;
    if (t.rfind("1-", 0) == 0 || t.rfind("1 -", 0) == 0) {
      comp = true;
      t = Trim(t.substr(t.find('-') + 1));
    }
    if (!t.empty() && t[0] == '-') {
      neg = true;
      t = Trim(t.substr(1));
    }
    bool notMod = false;
    if (!t.empty() && t[0] == '!') {
      notMod = true;
      t = t.substr(1);
    }
    std::string swz;
    size_t dot = t.rfind('.');
    size_t close = t.rfind(']');
    if (dot != std::string::npos && (close == std::string::npos || dot > close)) {
      swz = t.substr(dot + 1);
      t = t.substr(0, dot);
    }
    std::string suffix;
    size_t us = t.find('_');
    if (us != std::string::npos) {
      suffix = Lower(t.substr(us));
      t = t.substr(0, us);
    }
    std::string rel;
    size_t lb = t.find('[');
    if (lb != std::string::npos) {
      rel = t.substr(lb + 1, t.size() - lb - 2);
      t = t.substr(0, lb);
    }
    if (!Register(t, s.type, s.index)) {
      err = fmt::format("invalid source register '{}'", text);
      return false;
    }
    if (!rel.empty()) {
      // c[a0.x + 5] or c5[a0.x]
      std::string r = Lower(rel);
      size_t plus = r.find('+');
      if (plus != std::string::npos) {
        s.index = uint16_t(s.index + std::atoi(r.c_str() + plus + 1));
        r = Trim(r.substr(0, plus));
      }
      s.relative = true;
      std::string rr = r.substr(0, r.find('.'));
      if (!Register(rr, s.relType, s.relIndex)) {
        err = fmt::format("invalid relative address '{}'", rel);
        return false;
      }
      if (s.relType == RegType::Texture) s.relType = RegType::Addr;
      std::vector<int> rc;
      if (r.find('.') != std::string::npos && !Components(r.substr(r.find('.') + 1), rc)) {
        err = fmt::format("invalid relative address '{}'", rel);
        return false;
      }
      int c = rc.empty() ? 0 : rc[0];
      s.relSwizzle = MakeSwizzle(c, c, c, c);
    }
    if (!swz.empty()) {
      std::vector<int> c;
      if (!Components(swz, c)) {
        err = fmt::format("invalid swizzle '{}'", text);
        return false;
      }
      while (c.size() < 4) c.push_back(c.back());
      s.swizzle = MakeSwizzle(c[0], c[1], c[2], c[3]);
    }
    SrcMod m = SrcMod::None;
    if (suffix == "_bias") m = neg ? SrcMod::BiasNeg : SrcMod::Bias;
    else if (suffix == "_bx2") m = neg ? SrcMod::SignNeg : SrcMod::Sign;
    else if (suffix == "_x2") m = neg ? SrcMod::X2Neg : SrcMod::X2;
    else if (suffix == "_abs") m = neg ? SrcMod::AbsNeg : SrcMod::Abs;
    else if (suffix == "_dz") m = SrcMod::Dz;
    else if (suffix == "_dw") m = SrcMod::Dw;
    else if (!suffix.empty()) {
      err = fmt::format("unknown source modifier '{}'", suffix);
      return false;
    } else if (neg) m = SrcMod::Neg;
    if (comp) m = SrcMod::Comp;
    if (notMod) m = SrcMod::Not;
    s.mod = m;
    return true;
  }
};

const OpInfo* FindMnemonic(const std::string& name) {
  for (const OpInfo& info : AllOps())
    if (name == info.mnemonic) return &info;
  return nullptr;
}

}  // namespace

std::optional<Program> Assemble(const std::string& text, AsmError& error) {
  Program prog;
  Parser ps;
  bool haveVersion = false;
  std::istringstream in(text);
  std::string raw;
  int lineNo = 0;
  auto fail = [&](std::string msg) {
    error.line = lineNo;
    error.message = std::move(msg);
    return std::nullopt;
  };
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string line = raw;
    for (const char* c : {"//", ";"}) {
      size_t p = line.find(c);
      if (p != std::string::npos) line = line.substr(0, p);
    }
    line = Trim(line);
    if (line.empty()) continue;
    bool coissue = false;
    if (line[0] == '+') {
      coissue = true;
      line = Trim(line.substr(1));
    }
    Instruction inst;
    inst.coissue = coissue;
    if (line[0] == '(') {
      size_t close = line.find(')');
      if (close == std::string::npos) return fail("missing ')' after the predicate");
      inst.predicated = true;
      if (!ps.ParseSrc(line.substr(1, close - 1), inst.predicate)) return fail(ps.err);
      line = Trim(line.substr(close + 1));
    }
    size_t sp = line.find_first_of(" \t");
    std::string op = Lower(line.substr(0, sp));
    // Co-issue pairs exist only for ps_1_x arithmetic (the disassembler prints '+' only there).
    if (coissue && (!(ps.v.type == ShaderType::Pixel && ps.v.major == 1) || op.rfind("dcl", 0) == 0 ||
                    op.rfind("def", 0) == 0 || op.rfind("tex", 0) == 0 || op == "phase"))
      return fail(fmt::format("'+' (co-issue) is only for ps_1_x arithmetic instructions, not '{}'", op));
    std::string rest = sp == std::string::npos ? "" : Trim(line.substr(sp));
    if (!haveVersion) {
      if (op.size() == 6 && (op.rfind("vs_", 0) == 0 || op.rfind("ps_", 0) == 0)) {
        ps.v.type = op[0] == 'p' ? ShaderType::Pixel : ShaderType::Vertex;
        ps.v.major = uint8_t(op[3] - '0');
        ps.v.minor = op[5] == 'x' || op[5] == 'a' || op[5] == 'b' ? 1 : uint8_t(op[5] - '0');
        if (!Version::FromToken(ps.v.Token())) return fail(fmt::format("unknown shader version '{}'", op));
        // `vs_2_0 mov r0, v0` on one line: an instruction after the version would be dropped silently
        if (!rest.empty()) return fail(fmt::format("'{}' after the version '{}': one instruction a line", rest, op));
        prog.version = ps.v;
        haveVersion = true;
        continue;
      }
      return fail("the program must start with a version (vs_2_0, ps_2_0, ...)");
    }
    if (op == "phase") {
      if (!rest.empty()) return fail("phase takes no operands");
      inst.op = Opcode::Phase;
      prog.code.push_back(inst);
      continue;
    }
    // modifiers glued to the opcode: mad_sat_pp, dcl_texcoord1, texldp, if_gt, dcl_2d
    std::string base = op, mods;
    size_t us = op.find('_');
    if (us != std::string::npos) {
      base = op.substr(0, us);
      mods = op.substr(us);
    }
    std::vector<std::string> operands = SplitOperands(rest);
    if (base == "dcl") {
      inst.op = Opcode::Dcl;
      inst.hasDst = true;
      // dcl_texcoord1_pp v1 / dcl_2d s0 / dcl_centroid t0
      std::string usage;
      bool pp = false, centroid = false;
      for (size_t p = 0; p < mods.size();) {
        size_t q = mods.find('_', p + 1);
        std::string part = mods.substr(p + 1, q == std::string::npos ? std::string::npos : q - p - 1);
        if (part == "pp") pp = true;
        else if (part == "centroid") centroid = true;
        else usage = part;
        p = q == std::string::npos ? mods.size() : q;
      }
      if (operands.size() != 1 || !ps.ParseDst(operands[0], inst.dst)) return fail(ps.err.empty() ? "dcl takes one register" : ps.err);
      inst.dst.pp = pp;
      inst.dst.centroid = centroid;
      if (inst.dst.type == RegType::Sampler) {
        // a sampler is declared with its texture type only (dcl_2d, dcl_cube, dcl_volume; plain dcl = 2d)
        if ((!usage.empty() && usage != "2d" && usage != "cube" && usage != "volume") || pp || centroid)
          return fail(fmt::format("a sampler is declared as dcl_2d, dcl_cube or dcl_volume, not '{}'", op));
        inst.samplerType = usage == "cube" ? SamplerType::Cube : usage == "volume" ? SamplerType::Volume : SamplerType::Tex2D;
      } else if (!usage.empty()) {
        size_t d = usage.find_first_of("0123456789");
        std::string u = usage.substr(0, d);
        bool found = false;
        for (int k = 0; k <= 13; ++k)
          if (u == UsageName(DclUsage(k))) {
            inst.usage = DclUsage(k);
            found = true;
          }
        if (!found) return fail(fmt::format("unknown dcl usage '{}'", u));
        // the usage index is 4 bits of the token
        std::string digits = d == std::string::npos ? "" : usage.substr(d);
        if (digits.size() > 2 || digits.find_first_not_of("0123456789") != std::string::npos ||
            (!digits.empty() && std::atoi(digits.c_str()) > 15))
          return fail(fmt::format("invalid dcl usage index '{}' (0..15)", usage.substr(d)));
        inst.usageIndex = digits.empty() ? 0 : uint8_t(std::atoi(digits.c_str()));
        // ps_1_x/ps_2_x declare colour and texture-coordinate inputs by register alone (dcl v0, dcl t0)
        if (ps.v.type == ShaderType::Pixel && ps.v.major < 3 &&
            (inst.dst.type == RegType::Input || inst.dst.type == RegType::Texture))
          return fail(fmt::format("{} declares v# and t# without a usage (dcl v0, dcl t0)", ps.v.Name()));
      }
      prog.code.push_back(inst);
      continue;
    }
    if (base == "def" || base == "defi" || base == "defb") {
      if (!mods.empty()) return fail(fmt::format("'{}': {} takes no modifiers", op, base));
      inst.op = op == "def" ? Opcode::Def : op == "defi" ? Opcode::Defi : Opcode::Defb;
      inst.hasDst = true;
      size_t want = op == "defb" ? 2 : 5;
      if (operands.size() != want || !ps.ParseDst(operands[0], inst.dst)) return fail(fmt::format("{} takes a register and {} values", op, want - 1));
      RegType want_type = op == "def" ? RegType::Const : op == "defi" ? RegType::ConstInt : RegType::ConstBool;
      if (inst.dst.type != want_type || inst.dst.mask != 0xF)
        return fail(fmt::format("{} defines {} registers, not '{}'", op, op == "def" ? "c#" : op == "defi" ? "i#" : "b#",
                                operands[0]));
      for (size_t k = 1; k < operands.size(); ++k) {
        if (op == "def") {
          float f = std::strtof(operands[k].c_str(), nullptr);
          std::memcpy(&inst.values[k - 1], &f, 4);
        } else if (op == "defi") {
          char* end = nullptr;
          long long n = std::strtoll(operands[k].c_str(), &end, 0);
          if (end == operands[k].c_str() || *end || n < INT32_MIN || n > INT32_MAX)
            return fail(fmt::format("defi takes 32-bit integers, not '{}'", operands[k]));
          inst.values[k - 1] = uint32_t(int32_t(n));
        } else {
          std::string b = Lower(operands[k]);
          if (b != "true" && b != "false") return fail(fmt::format("defb takes true or false, not '{}'", operands[k]));
          inst.values[0] = b == "true" ? 1 : 0;
        }
      }
      prog.code.push_back(inst);
      continue;
    }
    std::string name = base;
    if (name == "texldp") name = "texld", inst.control = 1;
    if (name == "texldb") name = "texld", inst.control = 2;
    if (name == "tex") name = "texld";
    if (name == "texcrd") name = "texcoord";
    static const char* kCmp[] = {"", "gt", "eq", "ge", "lt", "ne", "le"};
    std::vector<std::string> suffixes;
    for (size_t p = 0; p < mods.size();) {
      size_t q = mods.find('_', p + 1);
      suffixes.push_back(mods.substr(p + 1, q == std::string::npos ? std::string::npos : q - p - 1));
      p = q == std::string::npos ? mods.size() : q;
    }
    Dst dmods;
    std::string cmpSuffix;  // a comparison (_gt ... _le): only if_comp, break_comp and setp_comp have one
    for (const std::string& sfx : suffixes) {
      bool cmp = false;
      for (int k = 1; k <= 6; ++k)
        if (sfx == kCmp[k]) inst.control = uint8_t(k), cmp = true;
      if (cmp) {
        cmpSuffix = sfx;
        continue;
      }
      if (sfx == "sat") dmods.sat = true;
      else if (sfx == "pp") dmods.pp = true;
      else if (sfx == "centroid") dmods.centroid = true;
      else if (sfx == "x2") dmods.shift = 1;
      else if (sfx == "x4") dmods.shift = 2;
      else if (sfx == "x8") dmods.shift = 3;
      else if (sfx == "d2") dmods.shift = -1;
      else if (sfx == "d4") dmods.shift = -2;
      else if (sfx == "d8") dmods.shift = -3;
      else return fail(fmt::format("unknown instruction modifier '_{}'", sfx));
    }
    const OpInfo* info = nullptr;
    if (name == "if") info = FindOp(uint16_t(inst.control ? Opcode::Ifc : Opcode::If));
    else if (name == "break") info = FindOp(uint16_t(inst.control ? Opcode::Breakc : Opcode::Break));
    else info = FindMnemonic(name);
    if (!info) return fail(fmt::format("unknown instruction '{}'", op));
    if (!cmpSuffix.empty() && info->op != Opcode::Ifc && info->op != Opcode::Breakc && info->op != Opcode::Setp)
      return fail(fmt::format("'{}' takes no comparison: '_{}' (the token's control field would hold it, and the "
                              "disassembly could not show it)",
                              name, cmpSuffix));
    inst.op = info->op;
    if (!Available(*info, prog.version)) return fail(fmt::format("'{}' is not available in {}", name, prog.version.Name()));
    int dsts, srcs;
    OperandCounts(*info, prog.version, dsts, srcs);
    if (int(operands.size()) != dsts + srcs)
      return fail(fmt::format("'{}' takes {} operands, {} given", name, dsts + srcs, operands.size()));
    size_t k = 0;
    if (dsts) {
      inst.hasDst = true;
      if (!ps.ParseDst(operands[k++], inst.dst)) return fail(ps.err);
      inst.dst.sat = dmods.sat;
      inst.dst.pp = dmods.pp;
      inst.dst.centroid = dmods.centroid;
      inst.dst.shift = dmods.shift;
    }
    for (; k < operands.size(); ++k) {
      Src s;
      if (!ps.ParseSrc(operands[k], s)) return fail(ps.err);
      inst.srcs.push_back(s);
    }
    prog.code.push_back(inst);
  }
  if (!haveVersion) return fail("empty program: no version");
  return prog;
}

}  // namespace hlslc::isa

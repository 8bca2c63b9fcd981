// Common subexpression elimination over the straight-line SSA list (values are pure). One hash-table lookup
// per instruction; constants compare by bit pattern (so -0 and +0, or two NaNs, are distinct values).
// The table is open addressing over instruction ids (the key is read from the instruction itself, which the loop
// does not change once it is in the table): no allocation per instruction.
#include <cstring>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

// add/mul/dot are commutative (min/max are not: min(-0, +0) is +0 but min(+0, -0) is -0, and a NaN
// operand returns the other one only in the second position)
bool Commutes(const ir::Inst& in) {
  return (in.op == ir::Op::Add || in.op == ir::Op::Mul || in.op == ir::Op::Dot) && in.args.size() == 2 &&
         in.args[0] > in.args[1];
}
ir::ValueId ArgOf(const ir::Inst& in, size_t n) { return Commutes(in) ? in.args[1 - n] : in.args[n]; }

std::array<uint32_t, 4> BitsOf(const ir::Inst& in) {
  std::array<uint32_t, 4> b{};
  if (in.op == ir::Op::Const) std::memcpy(b.data(), in.f.data(), sizeof b);
  return b;
}
std::array<uint8_t, 4> SwzOf(const ir::Inst& in) {
  return in.op == ir::Op::Swizzle ? in.swz : std::array<uint8_t, 4>{};
}

uint64_t Hash(const ir::Inst& in) {
  uint64_t h = 0x9E3779B97F4A7C15ull ^ (uint64_t(uint8_t(in.op)) << 8 | in.width);
  auto mix = [&h](uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xFF51AFD7ED558CCDull;
  };
  for (uint32_t b : BitsOf(in)) mix(b);
  std::array<uint8_t, 4> swz = SwzOf(in);
  mix(uint64_t(swz[0]) | uint64_t(swz[1]) << 8 | uint64_t(swz[2]) << 16 | uint64_t(swz[3]) << 24);
  mix(uint64_t(uint32_t(in.param)) << 32 | uint32_t(in.param2));
  for (size_t n = 0; n < in.args.size(); ++n) mix(ArgOf(in, n));
  return h ^ (h >> 29);
}

bool Same(const ir::Inst& a, const ir::Inst& b) {
  if (!(a.op == b.op && a.width == b.width && a.param == b.param && a.param2 == b.param2 &&
        a.args.size() == b.args.size() && BitsOf(a) == BitsOf(b) && SwzOf(a) == SwzOf(b)))
    return false;
  for (size_t n = 0; n < a.args.size(); ++n)
    if (ArgOf(a, n) != ArgOf(b, n)) return false;
  return true;
}

}  // namespace

bool Cse(ir::Function& f, const PassContext&) {
  size_t cap = 16;
  while (cap < 2 * f.insts.size()) cap *= 2;
  std::vector<uint32_t> table(cap, 0);  // instruction id + 1, 0 = empty
  Forwarder fwd(f.insts.size());
  bool changed = false;
  // Structured IR (ir.h): a value is reused only while the block defining it is open. Straight-line IR has one
  // block, so this costs nothing there.
  std::vector<uint32_t> blockOf;
  std::vector<bool> open(1, true);
  std::vector<uint32_t> stack;
  uint32_t current = 0;
  bool structured = !ir::IsStraightLine(f);
  if (structured) blockOf.assign(f.insts.size(), 0);
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    fwd.Resolve(in);
    if (structured) {
      blockOf[i] = current;
      if (in.op == ir::Op::If || in.op == ir::Op::Loop || in.op == ir::Op::Else) {
        if (in.op == ir::Op::Else && !stack.empty()) {
          open[stack.back()] = false;
          stack.pop_back();
        }
        open.push_back(true);
        stack.push_back(current = uint32_t(open.size() - 1));
      } else if ((in.op == ir::Op::EndIf || in.op == ir::Op::EndLoop) && !stack.empty()) {
        open[stack.back()] = false;
        stack.pop_back();
        current = stack.empty() ? 0 : stack.back();
      }
    }
    if (!ir::HasValue(in.op) || in.op == ir::Op::Load) continue;  // loads read memory: never merged
    size_t slot = size_t(Hash(in)) & (cap - 1);
    while (table[slot] != 0 && !Same(f.insts[table[slot] - 1], in)) slot = (slot + 1) & (cap - 1);
    if (table[slot] == 0) {
      table[slot] = uint32_t(i + 1);
      continue;
    }
    if (structured && !open[blockOf[table[slot] - 1]]) {  // the earlier one is out of scope: this one replaces it
      table[slot] = uint32_t(i + 1);
      continue;
    }
    fwd.Replace(ir::ValueId(i), ir::ValueId(table[slot] - 1));
    in.dead = true;
    changed = true;
  }
  fwd.Finish(f);
  return changed;
}

}  // namespace hlslc::opt

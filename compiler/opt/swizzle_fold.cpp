// Swizzle merging: x.yzx.zy -> x.xz; compose(a, b, c).y -> b; compose(a, b, c).xy -> compose(a, b) (parts
// whole and in order), compose(a, b, const2).xyz -> compose(a, b, const2.x) (a constant part taken in part); compose(x.x, x.y, x.z) -> x.xyz; and swizzles sink into single-use component-wise
// operations: (a * b).xyz -> a.xyz * b.xyz, so a float4 result truncated to float3 is computed as float3 and
// can be fused (mad) and written straight to a float3 output; compose(a, compose(b, c)) -> compose(a, b, c).
#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {
bool ComponentWise(ir::Op op) {
  switch (op) {
    case ir::Op::Neg: case ir::Op::Abs: case ir::Op::Sat: case ir::Op::Frc: case ir::Op::Add: case ir::Op::Mul:
    case ir::Op::Min: case ir::Op::Max: case ir::Op::Slt: case ir::Op::Sge: case ir::Op::Mad: case ir::Op::Lrp:
    case ir::Op::Cmp: return true;
    default: return false;
  }
}
}  // namespace

bool SwizzleFold(ir::Function& f, const PassContext&) {
  bool changed = false;
  bool appended = false;
  std::vector<int> uses = ir::UseCounts(f);
  size_t n = f.insts.size();
  for (size_t i = 0; i < n; ++i) {
    if (f.insts[i].dead) continue;
    if (f.insts[i].op == ir::Op::Swizzle && ComponentWise(f.insts[f.insts[i].args[0]].op) &&
        uses[f.insts[i].args[0]] == 1 && f.insts[i].width < f.insts[f.insts[i].args[0]].width) {
      ir::ValueId x = f.insts[i].args[0];
      ir::Inst op = f.insts[x];
      std::array<uint8_t, 4> swz = f.insts[i].swz;
      int width = f.insts[i].width;
      ir::ArgList args;
      for (ir::ValueId a : op.args) {
        if (f.insts[a].width == 1) {
          args.push_back(a);
          continue;
        }
        ir::Inst s;
        s.op = ir::Op::Swizzle;
        s.width = uint8_t(width);
        s.swz = swz;
        s.args = {a};
        s.loc = op.loc;
        args.push_back(Append(f, s));
      }
      ir::Inst& in = f.insts[i];
      in.op = op.op;
      in.args = args;
      in.loc = op.loc;
      in.partial = op.partial;  // a half operation stays _pp
      in.kind = op.kind;
      f.insts[x].dead = true;
      changed = appended = true;
      continue;
    }
    ir::Inst& in = f.insts[i];
    if (in.op == ir::Op::Swizzle) {
      const ir::Inst& src = f.insts[in.args[0]];
      if (src.op == ir::Op::Swizzle) {
        for (int k = 0; k < in.width; ++k) in.swz[size_t(k)] = src.swz[in.swz[size_t(k)]];
        in.args[0] = src.args[0];
        changed = true;
      } else if (src.op == ir::Op::Compose) {
        // Which part does each selected component come from?
        std::vector<std::pair<ir::ValueId, uint8_t>> picks;
        for (int k = 0; k < in.width; ++k) {
          int c = in.swz[size_t(k)];
          for (ir::ValueId part : src.args) {
            int w = f.insts[part].width;
            if (c < w) {
              picks.push_back({part, uint8_t(c)});
              break;
            }
            c -= w;
          }
        }
        bool samePart = true;
        for (auto& p : picks) samePart = samePart && p.first == picks[0].first;
        if (samePart && picks.size() == size_t(in.width)) {
          in.args[0] = picks[0].first;
          for (int k = 0; k < in.width; ++k) in.swz[size_t(k)] = picks[size_t(k)].second;
          changed = true;
        } else if (picks.size() == size_t(in.width)) {
          // whole parts in order: compose(a, b, c, d).xyz -> compose(a, b, c)
          ir::ArgList parts;
          size_t k = 0;
          bool whole = true;
          while (whole && k < picks.size()) {
            ir::ValueId part = picks[k].first;
            int w = f.insts[part].width;
            for (int c = 0; c < w; ++c)
              whole = whole && k + size_t(c) < picks.size() && picks[k + size_t(c)].first == part &&
                      picks[k + size_t(c)].second == c;
            parts.push_back(part);
            k += size_t(w);
          }
          if (whole && parts.size() > 1 && uses[in.args[0]] == 1) {
            in.op = ir::Op::Compose;
            in.args = parts;
            changed = true;
          } else if (!whole && uses[in.args[0]] == 1) {
            // runs of components of a part, in order, and one a constant part only partly taken:
            // compose(a, b, const2).xyz -> compose(a, b, const2.x) (const-fold makes the last a literal)
            ir::ArgList runs;
            bool ok = true, constPart = false;
            for (size_t q = 0; q < picks.size() && ok;) {
              ir::ValueId part = picks[q].first;
              size_t r = q;
              while (r < picks.size() && picks[r].first == part && picks[r].second == picks[q].second + (r - q)) ++r;
              const int w = f.insts[part].width;
              if (picks[q].second == 0 && int(r - q) == w) {
                runs.push_back(part);
              } else if (f.insts[part].op == ir::Op::Const) {
                ir::Inst sw;
                sw.op = ir::Op::Swizzle;
                sw.width = uint8_t(r - q);
                for (size_t c = q; c < r; ++c) sw.swz[c - q] = picks[c].second;
                sw.args = {part};
                sw.kind = f.insts[part].kind;
                sw.loc = f.insts[i].loc;
                runs.push_back(Append(f, std::move(sw)));
                constPart = true;
              } else {
                ok = false;
              }
              q = r;
            }
            if (ok && constPart && runs.size() > 1) {
              ir::Inst& c = f.insts[i];  // Append may move the list
              c.op = ir::Op::Compose;
              c.args = runs;
              changed = appended = true;
            } else if (constPart) {
              // not taken: the appended swizzles have no user (Reorder drops dead values on structured IR; DCE
              // removes them in straight-line code)
              for (ir::ValueId a : runs)
                if (a >= n) f.insts[a].dead = true;
            }
          }
        }
      }
    } else if (in.op == ir::Op::Compose) {
      // A compose of composes is one compose of their parts: compose(a, compose(b, c), d) -> compose(a, b, c, d)
      // (the inner one would be built in a temporary and copied; a flattened if's merge leaves such nests).
      bool nested = false;
      for (ir::ValueId part : in.args) nested = nested || f.insts[part].op == ir::Op::Compose;
      if (nested) {
        ir::ArgList parts;
        for (ir::ValueId part : in.args) {
          if (f.insts[part].op != ir::Op::Compose) {
            parts.push_back(part);
            continue;
          }
          for (ir::ValueId q : f.insts[part].args) parts.push_back(q);
        }
        in.args = parts;
        changed = true;
      }
      // All parts are swizzles (or whole copies) of one value -> a single swizzle.
      ir::ValueId base = UINT32_MAX;
      std::vector<uint8_t> comps;
      bool ok = true;
      for (ir::ValueId part : in.args) {
        const ir::Inst& p = f.insts[part];
        ir::ValueId b = p.op == ir::Op::Swizzle ? p.args[0] : part;
        if (base == UINT32_MAX) base = b;
        if (b != base) {
          ok = false;
          break;
        }
        for (int k = 0; k < p.width; ++k) comps.push_back(p.op == ir::Op::Swizzle ? p.swz[size_t(k)] : uint8_t(k));
      }
      if (ok && base != UINT32_MAX && comps.size() <= 4) {
        in.op = ir::Op::Swizzle;
        in.args = {base};
        for (size_t k = 0; k < comps.size(); ++k) in.swz[k] = comps[k];
        changed = true;
      } else if (!ok) {
        // adjacent parts reading one value -> one swizzle of it: compose(a.x, a.y, b) = compose(a.xy, b), and the
        // same scalar twice, compose(a, s, s) = compose(a, s.xx), as the front end composes components (one write
        // of them; a flattened nest of composes leaves them apart)
        auto baseOf = [&](ir::ValueId part) { return f.insts[part].op == ir::Op::Swizzle ? f.insts[part].args[0] : part; };
        for (size_t k = 0; k + 1 < f.insts[i].args.size(); ++k) {  // f.insts[i]: Append may move the list
          ir::ValueId b0 = baseOf(f.insts[i].args[k]);
          size_t run = 1;
          while (k + run < f.insts[i].args.size() && baseOf(f.insts[i].args[k + run]) == b0) ++run;
          if (run < 2) continue;
          ir::Inst sw;
          sw.op = ir::Op::Swizzle;
          sw.width = 0;
          for (size_t q = 0; q < run; ++q) {
            const ir::Inst& p = f.insts[f.insts[i].args[k + q]];
            for (int c = 0; c < p.width; ++c) sw.swz[sw.width++] = p.op == ir::Op::Swizzle ? p.swz[size_t(c)] : uint8_t(c);
          }
          sw.args = {b0};
          sw.partial = f.insts[b0].partial;
          sw.kind = f.insts[b0].kind;
          sw.loc = f.insts[i].loc;
          ir::ValueId id = Append(f, std::move(sw));
          ir::Inst& c = f.insts[i];
          c.args.erase(c.args.begin() + k + 1, c.args.begin() + k + run);
          c.args[k] = id;
          changed = appended = true;
        }
      }
    }
  }
  if (appended) Reorder(f);
  return changed;
}

}  // namespace hlslc::opt

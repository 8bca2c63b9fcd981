// Interpreter::Run: the instruction loop, the operations and flow control (included by vm/exec/ops-inl.h, once
// per SIMD target; no include guard on purpose).

// One instruction that is not flow control, under the execution mask m: the generic path (any operand form,
// modifier, predication, shift, fixed point and model), and the reference the planned steps (plan-inl.h) match.
template <class T, bool kZ, bool kRound> ExecStatus Interpreter<T, kZ, kRound>::Exec(const XInst& in, int pc, LaneMask m) {
  const Program& p = M.p_;
  const bool d3d9 = M.numerics_.math == MathMode::D3D9;
  const bool fixed = M.fixedRange_ != 0;
  using isa::Opcode;
  const int* slots = &M.srcSlot_[size_t(pc) * 5];
  auto S = [&](int k) { return Resolve(in.src[size_t(k)], slots[k], scratch_[k]); };
  // The result: in the destination register itself when no source is the destination and every lane writes.
  const bool inPlace = M.inPlace_[size_t(pc)] && m == kAll && !in.dst.shift && !fixed;
  V& d = inPlace ? R(in.dst.file, in.dst.index) : result_;
  const uint8_t wmask = in.dst.mask;
  // per component of the write mask: o[l] = fn(c, l)
  auto each = [&](auto fn) {
    for (int c = 0; c < 4; ++c) {
      if (!(wmask & (1 << c))) continue;
      T* __restrict o = d[size_t(c)].data();
      for (int l = 0; l < kLanes; ++l) o[l] = fn(c, l);
    }
  };
  auto map1 = [&](const Src<T>& a, auto fn) {
    for (int c = 0; c < 4; ++c) {
      if (!(wmask & (1 << c))) continue;
      T* __restrict o = d[size_t(c)].data();
      const T* __restrict x = a.c[c];
      for (int l = 0; l < kLanes; ++l) o[l] = fn(x[l]);
    }
  };
  auto map2 = [&](const Src<T>& a, const Src<T>& b, auto fn) {
    for (int c = 0; c < 4; ++c) {
      if (!(wmask & (1 << c))) continue;
      T* __restrict o = d[size_t(c)].data();
      const T* __restrict x = a.c[c];
      const T* __restrict y = b.c[c];
      for (int l = 0; l < kLanes; ++l) o[l] = fn(x[l], y[l]);
    }
  };
  auto map3 = [&](const Src<T>& a, const Src<T>& b, const Src<T>& e, auto fn) {
    for (int c = 0; c < 4; ++c) {
      if (!(wmask & (1 << c))) continue;
      T* __restrict o = d[size_t(c)].data();
      const T* __restrict x = a.c[c];
      const T* __restrict y = b.c[c];
      const T* __restrict z = e.c[c];
      for (int l = 0; l < kLanes; ++l) o[l] = fn(x[l], y[l], z[l]);
    }
  };
  // a scalar result per lane, replicated to the components of the write mask
  alignas(64) T sc[kLanes];
  auto replicate = [&]() {
    for (int c = 0; c < 4; ++c) {
      if (!(wmask & (1 << c))) continue;
      T* __restrict o = d[size_t(c)].data();
      for (int l = 0; l < kLanes; ++l) o[l] = sc[l];
    }
  };
  bool write = in.op != Opcode::Texkill;
  switch (in.op) {
    case Opcode::Nop: write = false; break;
    case Opcode::Mov:
      // vs_1_1 writes a0 with mov: "converted from floating point using rounding to nearest" (MSDocs mov - vs),
      // as mova does; ties go to even (docs/vm.md).
      if (in.dst.file == File::Addr) map1(S(0), [](T x) { return std::nearbyint(x); });
      else map1(S(0), [](T x) { return x; });
      break;
    case Opcode::Add: map2(S(0), S(1), [](T a, T b) { return a + b; }); break;
    case Opcode::Sub: map2(S(0), S(1), [](T a, T b) { return a - b; }); break;
    case Opcode::Mul: map2(S(0), S(1), [](T a, T b) { return Mul<kZ>(a, b); }); break;
    case Opcode::Mad: map3(S(0), S(1), S(2), [](T a, T b, T e) { return Mul<kZ>(a, b) + e; }); break;
    case Opcode::Min: map2(S(0), S(1), [](T a, T b) { return Min(a, b); }); break;
    case Opcode::Max: map2(S(0), S(1), [](T a, T b) { return Max(a, b); }); break;
    case Opcode::Slt: map2(S(0), S(1), [](T a, T b) { return a < b ? T(1) : T(0); }); break;
    case Opcode::Sge: map2(S(0), S(1), [](T a, T b) { return a >= b ? T(1) : T(0); }); break;
    case Opcode::Cmp: map3(S(0), S(1), S(2), [](T a, T b, T e) { return a >= 0 ? b : e; }); break;
    case Opcode::Cnd: map3(S(0), S(1), S(2), [](T a, T b, T e) { return a > T(0.5) ? b : e; }); break;
    case Opcode::Lrp: map3(S(0), S(1), S(2), [](T a, T b, T e) { return Mul<kZ>(a, b - e) + e; }); break;
    case Opcode::Frc: {
      map1(S(0), [](T x) { return Fraction(x); });
      // The result stays below 1 in the format it is written in too: under fp24/fp16 (and pp for a _pp frc)
      // a fraction just below 1 would round up to 1.0, so it becomes the format's largest value below 1
      // (1 - 2^-17 in s16e7, 1 - 2^-11 in s10e5).
      if constexpr (kRound) {
        if (M.rounding_ != Machine::Rounding::Pp || in.dst.pp) {
          const T below1 = M.rounding_ == Machine::Rounding::Fp24 ? T(1) - T(0x1p-17) : T(1) - T(0x1p-11);
          for (int c = 0; c < 4; ++c)
            if (wmask & (1 << c))
              for (T& x : d[size_t(c)]) x = x > below1 ? below1 : x;
        }
      }
      break;
    }
    case Opcode::Abs: map1(S(0), [](T x) { return std::fabs(x); }); break;
    case Opcode::Sgn: map1(S(0), [](T x) { return x > 0 ? T(1) : (x < 0 ? T(-1) : T(0)); }); break;
    case Opcode::Rcp: case Opcode::Rsq: case Opcode::Exp: case Opcode::Log: case Opcode::Expp: case Opcode::Logp: {
      const XSrc& s = in.src[0];
      bool replicated = s.swz[0] == s.swz[1] && s.swz[1] == s.swz[2] && s.swz[2] == s.swz[3];
      Src<T> a = S(0);
      const T* __restrict x = a.c[replicated ? 0 : 3];
      bool vs1 = !p.version.IsPixel() && p.version.major == 1;
      if (!d3d9 && in.op == Opcode::Rcp) {
        // 1/1 is 1 exactly, so Rcp's special case for 1 needs no test here
        for (int l = 0; l < kLanes; ++l) sc[l] = x[l] == 0 ? T(FLT_MAX) : T(1) / x[l];
        replicate();
        break;
      }
      if (!d3d9 && in.op == Opcode::Rsq) {
        for (int l = 0; l < kLanes; ++l) {
          T f = std::fabs(x[l]);
          sc[l] = f == 0 ? T(FLT_MAX) : T(1) / std::sqrt(f);
        }
        replicate();
        break;
      }
      for (int l = 0; l < kLanes; ++l) {
        T v = x[l], r = 0;
        switch (in.op) {
          case Opcode::Rcp: r = Rcp(v); break;
          case Opcode::Rsq: r = Rsq(v); break;
          case Opcode::Exp: case Opcode::Expp: r = std::exp2(v); break;
          default: r = Log2(v); break;
        }
        // d3d9: the result (in double) cut to the documented bits; the specified results (0 -> +-FLT_MAX) stay
        if (d3d9 && v != 0) r = T(TruncateBits(Transcendental(in.op, double(v)), GuaranteedBits(in.op)));
        sc[l] = r;
      }
      replicate();
      if (in.op == Opcode::Expp && vs1) {
        for (int l = 0; l < kLanes; ++l) {
          T v = x[l], fl = std::floor(v);
          T r[4] = {std::exp2(fl), v - fl, d3d9 ? T(TruncateBits(std::exp2(double(v)), 10)) : std::exp2(v), T(1)};
          for (int c = 0; c < 4; ++c)
            if (wmask & (1 << c)) d[size_t(c)][size_t(l)] = r[c];
        }
      }
      break;
    }
    case Opcode::Pow: {
      Src<T> a = S(0), b = S(1);
      for (int l = 0; l < kLanes; ++l) {
        T r = std::pow(std::fabs(a.c[0][l]), b.c[0][l]);
        if (d3d9) r = T(TruncateBits(std::pow(std::fabs(double(a.c[0][l])), double(b.c[0][l])), 15));
        sc[l] = r;
      }
      replicate();
      break;
    }
    case Opcode::Dp3: {
      Src<T> a = S(0), b = S(1);
      const T *__restrict a0 = a.c[0], *__restrict a1 = a.c[1], *__restrict a2 = a.c[2];
      const T *__restrict b0 = b.c[0], *__restrict b1 = b.c[1], *__restrict b2 = b.c[2];
      for (int l = 0; l < kLanes; ++l) {
        T s = T(0) + Mul<kZ>(a0[l], b0[l]);
        s = s + Mul<kZ>(a1[l], b1[l]);
        sc[l] = s + Mul<kZ>(a2[l], b2[l]);
      }
      replicate();
      break;
    }
    case Opcode::Dp4: {
      Src<T> a = S(0), b = S(1);
      const T *__restrict a0 = a.c[0], *__restrict a1 = a.c[1], *__restrict a2 = a.c[2], *__restrict a3 = a.c[3];
      const T *__restrict b0 = b.c[0], *__restrict b1 = b.c[1], *__restrict b2 = b.c[2], *__restrict b3 = b.c[3];
      for (int l = 0; l < kLanes; ++l) {
        T s = T(0) + Mul<kZ>(a0[l], b0[l]);
        s = s + Mul<kZ>(a1[l], b1[l]);
        s = s + Mul<kZ>(a2[l], b2[l]);
        sc[l] = s + Mul<kZ>(a3[l], b3[l]);
      }
      replicate();
      break;
    }
    case Opcode::Dp2add: {
      Src<T> a = S(0), b = S(1), e = S(2);
      for (int l = 0; l < kLanes; ++l) sc[l] = Mul<kZ>(a.c[0][l], b.c[0][l]) + Mul<kZ>(a.c[1][l], b.c[1][l]) + e.c[0][l];
      replicate();
      break;
    }
    case Opcode::M4x4: case Opcode::M4x3: case Opcode::M3x4: case Opcode::M3x3: case Opcode::M3x2: {
      int n = (in.op == Opcode::M4x4 || in.op == Opcode::M4x3) ? 4 : 3;
      int rows = (in.op == Opcode::M4x4 || in.op == Opcode::M3x4) ? 4 : (in.op == Opcode::M3x2 ? 2 : 3);
      Src<T> a = S(0);
      for (int r = 0; r < rows; ++r) {
        if (!(wmask & (1 << r))) continue;
        XSrc row = in.src[1];
        row.index = uint16_t(row.index + r);
        Src<T> b = Resolve(row, slots[1] >= 0 ? slots[1] + r : -1, scratch_[1]);
        T* __restrict o = d[size_t(r)].data();
        if (n == 4) {
          for (int l = 0; l < kLanes; ++l) {
            T s = T(0) + Mul<kZ>(a.c[0][l], b.c[0][l]);
            s = s + Mul<kZ>(a.c[1][l], b.c[1][l]);
            s = s + Mul<kZ>(a.c[2][l], b.c[2][l]);
            o[l] = s + Mul<kZ>(a.c[3][l], b.c[3][l]);
          }
        } else {
          for (int l = 0; l < kLanes; ++l) {
            T s = T(0) + Mul<kZ>(a.c[0][l], b.c[0][l]);
            s = s + Mul<kZ>(a.c[1][l], b.c[1][l]);
            o[l] = s + Mul<kZ>(a.c[2][l], b.c[2][l]);
          }
        }
      }
      break;
    }
    case Opcode::Nrm: {
      Src<T> a = S(0);
      const T *__restrict x = a.c[0], *__restrict y = a.c[1], *__restrict z = a.c[2];
      alignas(64) T f[kLanes];
      unsigned special = 0;
      for (int l = 0; l < kLanes; ++l) {
        T s = x[l] * x[l] + y[l] * y[l] + z[l] * z[l];
        f[l] = s;
        special |= (s >= std::numeric_limits<T>::min() && s <= std::numeric_limits<T>::max()) ? 0u : 1u;
      }
      if (!special) {
        for (int l = 0; l < kLanes; ++l) sc[l] = T(1) / std::sqrt(f[l]);
        for (int c = 0; c < 4; ++c) {
          if (!(wmask & (1 << c))) continue;
          T* __restrict o = d[size_t(c)].data();
          const T* __restrict v = a.c[c];
          for (int l = 0; l < kLanes; ++l) o[l] = v[l] * sc[l];
        }
      } else {
        for (int l = 0; l < kLanes; ++l) {
          T r[4];
          Normalize(x[l], y[l], z[l], a.c[3][l], r[0], r[1], r[2], r[3]);
          for (int c = 0; c < 4; ++c)
            if (wmask & (1 << c)) d[size_t(c)][size_t(l)] = r[c];
        }
      }
      break;
    }
    case Opcode::Crs: {
      Src<T> a = S(0), b = S(1);
      each([&](int c, int l) {
        switch (c) {
          case 0: return a.c[1][l] * b.c[2][l] - a.c[2][l] * b.c[1][l];
          case 1: return a.c[2][l] * b.c[0][l] - a.c[0][l] * b.c[2][l];
          case 2: return a.c[0][l] * b.c[1][l] - a.c[1][l] * b.c[0][l];
          default: return T(0);
        }
      });
      break;
    }
    case Opcode::Lit: {
      Src<T> a = S(0);
      each([&](int c, int l) {
        T nl = a.c[0][l], nh = a.c[1][l];
        if (c == 0 || c == 3) return T(1);
        if (c == 1) return nl > 0 ? nl : T(0);
        T pw = std::fmax(T(-127.9961f), std::fmin(T(127.9961f), a.c[3][l]));
        return (nl > 0 && nh > 0) ? std::pow(nh, pw) : T(0);
      });
      break;
    }
    case Opcode::Dst: {
      Src<T> a = S(0), b = S(1);
      each([&](int c, int l) { return c == 0 ? T(1) : c == 1 ? Mul<kZ>(a.c[1][l], b.c[1][l]) : c == 2 ? a.c[2][l] : b.c[3][l]; });
      break;
    }
    case Opcode::Sincos: {
      Src<T> a = S(0);
      each([&](int c, int l) { return c == 0 ? std::cos(a.c[0][l]) : c == 1 ? std::sin(a.c[0][l]) : T(0); });
      break;
    }
    case Opcode::Mova: map1(S(0), [](T x) { return std::nearbyint(x); }); break;
    case Opcode::Dsx: case Opcode::Dsy: {
      Src<T> a = S(0);
      const int other = in.op == Opcode::Dsx ? 1 : 2;
      each([&](int c, int l) {
        int q = l & ~3;
        return a.c[c][q + other] - a.c[c][q];
      });
      break;
    }
    case Opcode::Texkill: {
      V& r = R(in.dst.file, in.dst.index);
      int n = p.version.major == 1 ? 3 : 4;
      for (int l = 0; l < kLanes; ++l) {
        if (!(m & (LaneMask(1) << l))) continue;
        for (int c = 0; c < n; ++c)
          if ((in.dst.mask & (1 << c)) && r[size_t(c)][size_t(l)] < 0) M.killed |= LaneMask(1) << l;
      }
      break;
    }
    case Opcode::Texcoord: {
      if (in.nsrc == 0) {  // ps_1_1-1_3 texcoord t#: the interpolated coordinate, clamped to 0..1, w = 1
        const V& t = R(in.dst.file, in.dst.index);
        each([&](int c, int l) { return c == 3 ? T(1) : std::clamp(t[size_t(c)][size_t(l)], T(0), T(1)); });
      } else {  // ps_1_4 texcrd r#, t#
        map1(S(0), [](T x) { return x; });
      }
      break;
    }
    case Opcode::Tex: case Opcode::Texldl: case Opcode::Texldd: {
      if (p.version.IsPixel() && p.version.major == 1) {
        // tex t<n> (coordinate t<n>) / ps_1_4 texld r<n>, t#|r#: sample stage n
        if (in.nsrc == 0) scratch_[0] = R(in.dst.file, in.dst.index);
        else Materialize(in.src[0], slots[0], scratch_[0]);
        M.Sample<T>(in, scratch_[0], in.dst.index, d, 0, nullptr, nullptr);
        break;
      }
      Materialize(in.src[0], slots[0], scratch_[0]);
      int sampler = in.src[1].index;
      int mode = in.op == Opcode::Texldl ? 3 : in.control;  // 0 plain, 1 projected, 2 biased, 3 explicit lod
      if (in.op == Opcode::Texldd) {
        Materialize(in.src[2], slots[2], scratch_[2]);
        Materialize(in.src[3], slots[3], scratch_[3]);
        M.Sample<T>(in, scratch_[0], sampler, d, 4, &scratch_[2], &scratch_[3]);
      } else {
        M.Sample<T>(in, scratch_[0], sampler, d, mode, nullptr, nullptr);
      }
      break;
    }
    case Opcode::Setp: map2(S(0), S(1), [&](T a, T b) { return Compare(in.control, a, b) ? T(1) : T(0); }); break;
    default: return ExecStatus::BadProgram;  // ps_1_x texture-address ops: not executed yet
  }
  if (!write || !m) return ExecStatus::Ok;
  if (inPlace) {
    Finish(in.dst);
  } else if (in.predicated) {
    Src<T> pv = Resolve(in.pred, slots[4], scratch_[4]);
    for (int c = 0; c < 4; ++c) {
      const T* pc4 = pv.c[c];
      LaneMask pm = LanesWhere([&](int l) { return pc4[l] != 0; });
      XDst one = in.dst;
      one.mask = uint8_t(in.dst.mask & (1 << c));
      if (one.mask) Write(one, d, m & pm);
    }
  } else {
    Write(in.dst, d, m);
  }
  return ExecStatus::Ok;
}

template <class T, bool kZ, bool kRound> ExecStatus Interpreter<T, kZ, kRound>::Run() {
  const Program& p = M.p_;
  struct Frame {
    isa::Opcode kind;
    LaneMask saved;
    LaneMask cond;
    int start;
    int count;
    int step;
    double savedLoop;
    LaneMask broken;
  };
  std::vector<Frame> frames;
  std::vector<int> calls;
  LaneMask m = kAll;
  const auto& code = p.code;
  auto brokenMask = [&]() {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it)
      if (it->kind == isa::Opcode::Loop || it->kind == isa::Opcode::Rep) return it->broken;
    return LaneMask(0);
  };
  uint64_t steps = 0;  // the step limit is per Run: per invocation (vertex or pixel), not per draw
  const PlanStep* plan = Plan();
  if (plan && M.straight_ && code.size() <= M.stepLimit) {
    // Straight-line code: every instruction runs over the whole batch, in order, and the step limit cannot be
    // reached; the counts are those of the loop below.
    const size_t n = code.size();
    for (size_t pc = 0; pc < n; ++pc) {
      if (plan[pc].fn) {
        RunStep(plan[pc], code[pc].dst);
        continue;
      }
      ExecStatus st = Exec(code[pc], int(pc), kAll);
      if (st != ExecStatus::Ok) {
        M.stats.instructions += pc + 1;
        M.stats.laneInstructions += (pc + 1) * kLanes;
        return st;
      }
    }
    M.stats.instructions += n;
    M.stats.laneInstructions += n * kLanes;
    return ExecStatus::Ok;
  }
  for (int pc = 0; pc < int(code.size()); ++pc) {
    const XInst& in = code[size_t(pc)];
    ++M.stats.instructions;
    if (++steps > M.stepLimit) return ExecStatus::StepLimit;
    M.stats.laneInstructions += kLanes;
    using isa::Opcode;
    const int* slots = &M.srcSlot_[size_t(pc) * 5];
    auto S = [&](int k) { return Resolve(in.src[size_t(k)], slots[k], scratch_[k]); };
    switch (in.op) {
      // ---- flow control ----
      case Opcode::If: case Opcode::Ifc: {
        LaneMask cond = 0;
        if (in.op == Opcode::If) {
          Src<T> b = S(0);
          cond = LanesWhere([&](int l) { return b.c[0][l] != 0; });
        } else {
          Src<T> a = S(0), b = S(1);
          cond = LanesWhere([&](int l) { return Compare(in.control, a.c[0][l], b.c[0][l]); });
        }
        frames.push_back({Opcode::If, m, cond, pc, 0, 0, 0, 0});
        m &= cond;
        if (!m) pc = in.target - 1;  // land on the else (which enables the other lanes) or the endif
        break;
      }
      case Opcode::Else: {
        if (frames.empty()) return ExecStatus::BadProgram;
        Frame& f = frames.back();
        m = f.saved & ~f.cond & ~brokenMask();
        if (!m) pc = in.target - 1;
        break;
      }
      case Opcode::Endif: {
        if (frames.empty()) return ExecStatus::BadProgram;
        LaneMask saved = frames.back().saved;
        frames.pop_back();
        m = saved & ~brokenMask();
        break;
      }
      case Opcode::Rep: case Opcode::Loop: {
        const Constants* constants = M.constants_;
        const size_t ii = in.src[in.op == Opcode::Loop ? 1 : 0].index;
        const auto* ic = constants && ii < constants->i.size() ? &constants->i[ii] : nullptr;
        int count = ic ? std::clamp((*ic)[0], 0, 255) : 0;
        Frame f{in.op, m, 0, pc, count, ic ? (*ic)[2] : 0, 0, 0};
        if (in.op == Opcode::Loop) {
          V& aL = R(File::Loop, 0);
          f.savedLoop = double(aL[0][0]);
          for (auto& c : aL) c.fill(T(ic ? (*ic)[1] : 0));
        }
        frames.push_back(f);
        if (count == 0 || !m) {
          pc = in.target;
          m = frames.back().saved;
          frames.pop_back();
        }
        break;
      }
      case Opcode::Endrep: case Opcode::Endloop: {
        if (frames.empty()) return ExecStatus::BadProgram;
        Frame& f = frames.back();
        if (--f.count > 0 && (m & ~f.broken)) {
          if (f.kind == Opcode::Loop)
            for (auto& c : R(File::Loop, 0))
              for (T& x : c) x += T(f.step);
          m = f.saved & ~f.broken;
          pc = f.start;
        } else {
          if (f.kind == Opcode::Loop)
            for (auto& c : R(File::Loop, 0)) c.fill(T(f.savedLoop));
          m = f.saved;
          frames.pop_back();
          m &= ~brokenMask();
        }
        break;
      }
      case Opcode::Break: case Opcode::Breakc: case Opcode::Breakp: {
        LaneMask cond = 0;
        if (in.op == Opcode::Break) cond = kAll;
        else if (in.op == Opcode::Breakc) {
          Src<T> a = S(0), b = S(1);
          cond = LanesWhere([&](int l) { return Compare(in.control, a.c[0][l], b.c[0][l]); });
        } else {
          Src<T> a = S(0);
          cond = LanesWhere([&](int l) { return a.c[0][l] != 0; });
        }
        for (auto it = frames.rbegin(); it != frames.rend(); ++it)
          if (it->kind == Opcode::Loop || it->kind == Opcode::Rep) {
            it->broken |= m & cond;
            break;
          }
        m &= ~cond;
        break;
      }
      case Opcode::Call: case Opcode::Callnz: {
        bool go = true;
        if (in.op == Opcode::Callnz) {
          Src<T> b = S(1);
          go = b.c[0][0] != 0;
        }
        if (go) {
          if (calls.size() >= 16) return ExecStatus::CallDepth;
          calls.push_back(pc);
          pc = in.target;
        }
        break;
      }
      case Opcode::Ret: {
        if (calls.empty()) return ExecStatus::Ok;  // ret ends the main program
        pc = calls.back();
        calls.pop_back();
        break;
      }
      case Opcode::Label: break;
      default: {
        // every other instruction: its planned step when the whole batch runs it, else the generic path
        if (plan && m == kAll && plan[pc].fn) {
          RunStep(plan[size_t(pc)], in.dst);
          break;
        }
        ExecStatus st = Exec(in, pc, m);
        if (st != ExecStatus::Ok) return st;
        break;
      }
    }
  }
  return ExecStatus::Ok;
}

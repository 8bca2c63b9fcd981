// The operations measured, with their exact definitions (MPFR at kPrec bits, from the instruction's documented
// semantics: MSDocs pseudo-code and docs/vm.md) and the input domains they are sampled over.
#include <cmath>
#include <numbers>

#include "accuracy.h"

namespace hlslc::accuracy {

namespace {

using Out = std::array<Big, 4>;
constexpr mpfr_rnd_t N = MPFR_RNDN;

// Finite values at the edges of format f: zeros, denormals, the smallest normal, around 1, near the largest.
double Edge(Rng& r, const Format& f) {
  const double v[] = {0.0,
                      f.denormals ? std::ldexp(1.0, f.emin - f.p + 1) : 0.0,
                      f.denormals ? std::ldexp(1.0, f.emin) - std::ldexp(1.0, f.emin - f.p + 1) : 0.0,
                      std::ldexp(1.0, f.emin),
                      0.5,
                      1.0,
                      1.0 + std::ldexp(1.0, 1 - f.p),
                      1.0 - std::ldexp(1.0, -f.p),
                      2.0,
                      3.0,
                      std::ldexp(2.0 - std::ldexp(1.0, 1 - f.p), f.emax - 1),
                      std::ldexp(2.0 - std::ldexp(1.0, 1 - f.p), f.emax)};
  double x = v[r.Bits() % std::size(v)];
  return (r.Bits() & 1) ? -x : x;
}

// Domains of per-component ops: every source drawn the same way.
Domain Each(std::string name, int nsrc, std::function<double(Rng&, const Format&)> g) {
  return {std::move(name), [nsrc, g](Rng& r, const Format& f, Inputs& in) {
            for (int s = 0; s < nsrc; ++s) in[size_t(s)][0] = g(r, f);
          }};
}
Domain Range(std::string name, int nsrc, double lo, double hi) {
  return Each(std::move(name), nsrc, [lo, hi](Rng& r, const Format& f) { return r.Uniform(lo, hi, f); });
}
Domain Full(int nsrc, bool sign = true) {
  return Each(sign ? "full range" : "full range, x > 0", nsrc, [sign](Rng& r, const Format& f) { return r.Full(sign, f); });
}
// Magnitudes 2^(emin/2) .. 2^(emax/2): products of two stay in the normal range.
Domain Wide(int nsrc) {
  return Each("2^±emax/2", nsrc, [](Rng& r, const Format& f) { return r.LogUniform(f.emin / 2, f.emax / 2, true, f); });
}
Domain Edges(int nsrc, bool zero = true) {
  return Each(zero ? "edges" : "edges, x != 0", nsrc, [zero](Rng& r, const Format& f) {
    double x;
    do x = Edge(r, f);
    while (!zero && x == 0);
    return x;
  });
}
// Vector domains: all components of all sources drawn the same way.
Domain Vectors(std::string name, int nsrc, std::function<double(Rng&, const Format&)> g) {
  return {std::move(name), [nsrc, g](Rng& r, const Format& f, Inputs& in) {
            for (int s = 0; s < nsrc; ++s)
              for (double& x : in[size_t(s)]) x = g(r, f);
          }};
}
Domain VecRange(int nsrc, double lo, double hi) {
  return Vectors("[" + std::to_string(int(lo)) + ", " + std::to_string(int(hi)) + "]", nsrc,
                 [lo, hi](Rng& r, const Format& f) { return r.Uniform(lo, hi, f); });
}
Domain VecWide(int nsrc) {
  return Vectors("2^±emax/2", nsrc, [](Rng& r, const Format& f) { return r.LogUniform(f.emin / 2, f.emax / 2, true, f); });
}
Domain VecEdges(int nsrc) { return Vectors("edges", nsrc, [](Rng& r, const Format& f) { return Edge(r, f); }); }

void Set(Big& b, double x) { mpfr_set_d(b.v, x, N); }

// sum_i a_i * b_i (+ c) at kPrec bits, and the sum of the magnitudes of its terms
void Dot(const Inputs& in, int n, bool addC, Big& sum, Big& mag) {
  Big p;
  mpfr_set_zero(sum.v, 1);
  mpfr_set_zero(mag.v, 1);
  for (int i = 0; i < n; ++i) {
    Set(p, in[0][size_t(i)]);
    Big b(in[1][size_t(i)]);
    mpfr_mul(p.v, p.v, b.v, N);
    mpfr_add(sum.v, sum.v, p.v, N);
    mpfr_abs(p.v, p.v, N);
    mpfr_add(mag.v, mag.v, p.v, N);
  }
  if (addC) {
    Big c(in[2][0]);
    mpfr_add(sum.v, sum.v, c.v, N);
    mpfr_abs(c.v, c.v, N);
    mpfr_add(mag.v, mag.v, c.v, N);
  }
}

Op Unary(std::string name, std::function<void(Big&, const Big&)> f, std::vector<Domain> d, bool vertex = false) {
  Op op;
  op.name = name;
  op.vertex = vertex;
  op.scalar = true;
  op.text = name + "{pp} r0.{c}, v0.{c}";
  op.exact = [f](const Inputs& in, Out& o) {
    Big a(in[0][0]);
    f(o[0], a);
  };
  op.domains = std::move(d);
  return op;
}

Op Componentwise(std::string name, int nsrc, std::function<void(Big&, const Big&, const Big&, const Big&)> f,
                 std::vector<Domain> d, bool vertex = false) {
  Op op;
  op.name = name;
  op.vertex = vertex;
  op.nsrc = nsrc;
  op.text = name + "{pp} r0, v0";
  for (int s = 1; s < nsrc; ++s) op.text += ", v" + std::to_string(s);
  op.exact = [f](const Inputs& in, Out& o) {
    Big a(in[0][0]), b(in[1][0]), c(in[2][0]);
    f(o[0], a, b, c);
  };
  op.domains = std::move(d);
  return op;
}

Op Vector(std::string name, int nsrc, std::string text, uint8_t compare, std::function<void(const Inputs&, Out&)> f,
          std::vector<Domain> d, bool vertex = false) {
  Op op;
  op.name = std::move(name);
  op.vertex = vertex;
  op.perComponent = false;
  op.nsrc = nsrc;
  op.text = std::move(text);
  op.compare = compare;
  op.exact = std::move(f);
  op.domains = std::move(d);
  return op;
}

double Pi() { return std::numbers::pi; }

}  // namespace

std::vector<Op> AllOps() {
  std::vector<Op> ops;
  auto binary = [](mpfr_t o, const mpfr_t a, const mpfr_t b, int k) {
    if (k == 0) mpfr_add(o, a, b, N);
    if (k == 1) mpfr_sub(o, a, b, N);
    if (k == 2) mpfr_mul(o, a, b, N);
  };
  const char* names[] = {"add", "sub", "mul"};
  for (int k = 0; k < 3; ++k)
    ops.push_back(Componentwise(
        names[k], 2, [binary, k](Big& o, const Big& a, const Big& b, const Big&) { binary(o.v, a.v, b.v, k); },
        {Range("[-8, 8]", 2, -8, 8), Full(2), Edges(2)}));

  Op mad = Componentwise(
      "mad", 3, [](Big& o, const Big& a, const Big& b, const Big& c) { mpfr_fma(o.v, a.v, b.v, c.v, N); },
      {Range("[-8, 8]", 3, -8, 8), Range("[0, 4]", 3, 0, 4), Wide(3), Edges(3)});
  mad.unit = Unit::Terms;
  mad.terms = [](const Inputs& in, Out& o) {
    Big a(in[0][0]), b(in[1][0]), c(in[2][0]);
    mpfr_mul(o[0].v, a.v, b.v, N);
    mpfr_abs(o[0].v, o[0].v, N);
    mpfr_abs(c.v, c.v, N);
    mpfr_add(o[0].v, o[0].v, c.v, N);
  };
  ops.push_back(std::move(mad));

  ops.push_back(Unary("rcp", [](Big& o, const Big& a) { mpfr_ui_div(o.v, 1, a.v, N); },
                      {Range("(1, 2)", 1, 1, 2), Range("[-8, 8]", 1, -8, 8), Full(1), Edges(1, false)}));
  for (Domain& d : ops.back().domains) {  // rcp(0) is a special value, not a rounding question
    auto draw = d.draw;
    d.draw = [draw](Rng& r, const Format& f, Inputs& in) {
      do draw(r, f, in);
      while (in[0][0] == 0);
    };
  }
  auto rsq = [](Big& o, const Big& a) {
    mpfr_abs(o.v, a.v, N);
    mpfr_rec_sqrt(o.v, o.v, N);
  };
  ops.push_back(Unary("rsq", rsq, {Range("(1, 4)", 1, 1, 4), Full(1), Edges(1, false)}));
  ops.back().domains[1].draw = [](Rng& r, const Format& f, Inputs& in) {
    do in[0][0] = r.Full(true, f);
    while (in[0][0] == 0);
  };
  auto exp2 = [](Big& o, const Big& a) { mpfr_exp2(o.v, a.v, N); };
  auto expFull = [](Rng& r, const Format& f) { return r.Uniform(f.emin - f.p, f.emax + 1, f); };
  ops.push_back(Unary("exp", exp2, {Range("[-8, 8]", 1, -8, 8), Range("[0, 1)", 1, 0, 1),
                                    Each("[emin-p, emax+1]", 1, expFull), Edges(1)}));
  auto log2 = [](Big& o, const Big& a) {
    mpfr_abs(o.v, a.v, N);
    mpfr_log2(o.v, o.v, N);
  };
  auto nonzero = [](Rng& r, const Format& f) {
    double x;
    do x = r.Full(true, f);
    while (x == 0);
    return x;
  };
  ops.push_back(Unary("log", log2, {Range("(0.5, 2)", 1, 0.5, 2), Each("full range, x != 0", 1, nonzero), Edges(1, false)}));
  for (Domain& d : ops.back().domains) {
    auto draw = d.draw;
    d.draw = [draw](Rng& r, const Format& f, Inputs& in) {
      do draw(r, f, in);
      while (in[0][0] == 0);
    };
  }
  ops.back().domains[0].draw = [](Rng& r, const Format& f, Inputs& in) {
    do in[0][0] = r.Uniform(0.5, 2, f);
    while (in[0][0] == 0);
  };
  Op pow;
  pow.name = "pow";
  pow.scalar = true;
  pow.nsrc = 2;
  pow.text = "pow{pp} r0.{c}, v0.{c}, v1.{c}";
  pow.exact = [](const Inputs& in, Out& o) {
    Big a(std::fabs(in[0][0])), b(in[1][0]);
    mpfr_pow(o[0].v, a.v, b.v, N);
  };
  pow.domains = {{"x (0, 8], y [-8, 8]",
                  [](Rng& r, const Format& f, Inputs& in) {
                    do in[0][0] = r.Uniform(0, 8, f);
                    while (in[0][0] == 0);
                    in[1][0] = r.Uniform(-8, 8, f);
                  }},
                 {"x full range, y [-2, 2]",
                  [](Rng& r, const Format& f, Inputs& in) {
                    in[0][0] = r.Full(true, f);
                    in[1][0] = r.Uniform(-2, 2, f);
                  }},
                 Edges(2)};
  ops.push_back(std::move(pow));
  // vs_2_0+ expp/logp: the partial-precision forms of exp/log (vs_1_1's expp is a different instruction)
  ops.push_back(Unary("expp", exp2, {Range("[-8, 8]", 1, -8, 8), Each("[emin-p, emax+1]", 1, expFull)}, true));
  ops.push_back(Unary("logp", log2, {Range("(0.5, 2)", 1, 0.5, 2), Each("full range, x != 0", 1, nonzero)}, true));
  ops.back().domains[0].draw = [](Rng& r, const Format& f, Inputs& in) {
    do in[0][0] = r.Uniform(0.5, 2, f);
    while (in[0][0] == 0);
  };

  auto frc = [](Big& o, const Big& a) {
    Big fl;
    mpfr_floor(fl.v, a.v);
    mpfr_sub(o.v, a.v, fl.v, N);
  };
  ops.push_back(Componentwise(
      "frc", 1, [frc](Big& o, const Big& a, const Big&, const Big&) { frc(o, a); },
      {Range("[-8, 8]", 1, -8, 8), Each("(-2^-8, 0)", 1, [](Rng& r, const Format& f) { return -r.LogUniform(f.emin, -9, false, f); }),
       Full(1), Edges(1)}));
  ops.push_back(Componentwise(
      "min", 2, [](Big& o, const Big& a, const Big& b, const Big&) { mpfr_set(o.v, mpfr_less_p(a.v, b.v) ? a.v : b.v, N); },
      {Range("[-8, 8]", 2, -8, 8), Full(2), Edges(2)}));
  ops.push_back(Componentwise(
      "max", 2, [](Big& o, const Big& a, const Big& b, const Big&) { mpfr_set(o.v, mpfr_greaterequal_p(a.v, b.v) ? a.v : b.v, N); },
      {Range("[-8, 8]", 2, -8, 8), Full(2), Edges(2)}));
  ops.push_back(Componentwise(
      "abs", 1, [](Big& o, const Big& a, const Big&, const Big&) { mpfr_abs(o.v, a.v, N); }, {Full(1), Edges(1)}));
  ops.push_back(Componentwise(
      "cmp", 3, [](Big& o, const Big& a, const Big& b, const Big& c) { mpfr_set(o.v, mpfr_sgn(a.v) >= 0 ? b.v : c.v, N); },
      {Range("[-8, 8]", 3, -8, 8), Edges(3)}));
  ops.push_back(Componentwise(
      "slt", 2, [](Big& o, const Big& a, const Big& b, const Big&) { mpfr_set_si(o.v, mpfr_less_p(a.v, b.v) ? 1 : 0, N); },
      {Range("[-8, 8]", 2, -8, 8), Edges(2)}, true));
  ops.push_back(Componentwise(
      "sge", 2, [](Big& o, const Big& a, const Big& b, const Big&) { mpfr_set_si(o.v, mpfr_greaterequal_p(a.v, b.v) ? 1 : 0, N); },
      {Range("[-8, 8]", 2, -8, 8), Edges(2)}, true));

  Op lrp = Componentwise(
      "lrp", 3,
      [](Big& o, const Big& a, const Big& b, const Big& c) {  // a*b + (1-a)*c = a*(b-c) + c
        mpfr_sub(o.v, b.v, c.v, N);
        mpfr_fma(o.v, a.v, o.v, c.v, N);
      },
      {{"s [0, 1], a, b [-8, 8]",
        [](Rng& r, const Format& f, Inputs& in) {
          in[0][0] = r.Uniform(0, 1, f);
          in[1][0] = r.Uniform(-8, 8, f);
          in[2][0] = r.Uniform(-8, 8, f);
        }},
       Wide(3)});
  lrp.unit = Unit::Terms;
  lrp.terms = [](const Inputs& in, Out& o) {  // |s (a - b)| + |b|
    Big s(in[0][0]), a(in[1][0]), b(in[2][0]);
    mpfr_sub(o[0].v, a.v, b.v, N);
    mpfr_mul(o[0].v, o[0].v, s.v, N);
    mpfr_abs(o[0].v, o[0].v, N);
    mpfr_abs(b.v, b.v, N);
    mpfr_add(o[0].v, o[0].v, b.v, N);
  };
  ops.push_back(std::move(lrp));

  // Dot products: the result is replicated; x is compared.
  struct DotSpec {
    const char* name;
    int n;
    bool addC;
    const char* text;
  };
  for (DotSpec s : {DotSpec{"dp2add", 2, true, "dp2add{pp} r0, v0, v1, v2.x"}, DotSpec{"dp3", 3, false, "dp3{pp} r0, v0, v1"},
                    DotSpec{"dp4", 4, false, "dp4{pp} r0, v0, v1"}}) {
    Op op = Vector(
        s.name, s.addC ? 3 : 2, s.text, 0x1,
        [s](const Inputs& in, Out& o) {
          Big mag;
          Dot(in, s.n, s.addC, o[0], mag);
        },
        {VecRange(s.addC ? 3 : 2, -8, 8), VecWide(s.addC ? 3 : 2), VecEdges(s.addC ? 3 : 2)});
    op.unit = Unit::Terms;
    op.terms = [s](const Inputs& in, Out& o) {
      Big sum;
      Dot(in, s.n, s.addC, sum, o[0]);
    };
    ops.push_back(std::move(op));
  }

  // nrm: (x, y, z, w) / sqrt(x² + y² + z²), the zero vector excluded (a special value)
  auto nrmDomain = [](Domain d) {
    auto draw = d.draw;
    d.draw = [draw](Rng& r, const Format& f, Inputs& in) {
      do draw(r, f, in);
      while (in[0][0] == 0 && in[0][1] == 0 && in[0][2] == 0);
    };
    return d;
  };
  ops.push_back(Vector(
      "nrm", 1, "nrm{pp} r0, v0", 0xF,
      [](const Inputs& in, Out& o) {
        Big len, t;
        for (int c = 0; c < 3; ++c) {
          Set(t, in[0][size_t(c)]);
          mpfr_sqr(t.v, t.v, N);
          mpfr_add(len.v, len.v, t.v, N);
        }
        mpfr_rec_sqrt(len.v, len.v, N);
        for (int c = 0; c < 4; ++c) {
          Set(o[size_t(c)], in[0][size_t(c)]);
          mpfr_mul(o[size_t(c)].v, o[size_t(c)].v, len.v, N);
        }
      },
      {nrmDomain(VecRange(1, -8, 8)), nrmDomain(Vectors("full range", 1, [](Rng& r, const Format& f) { return r.Full(true, f); })),
       nrmDomain(VecEdges(1))}));

  ops.push_back(Vector(
      "sincos", 1, "sincos{pp} r0.xy, v0.x", 0x3,
      [](const Inputs& in, Out& o) {
        Big a(in[0][0]);
        mpfr_sin_cos(o[1].v, o[0].v, a.v, N);
      },
      {{"[-pi, pi]", [](Rng& r, const Format& f, Inputs& in) { in[0][0] = r.Uniform(-Pi(), Pi(), f); }},
       {"[-256, 256]", [](Rng& r, const Format& f, Inputs& in) { in[0][0] = r.Uniform(-256, 256, f); }}}));

  Op crs = Vector(
      "crs", 2, "crs{pp} r0.xyz, v0, v1", 0x7,
      [](const Inputs& in, Out& o) {
        for (int c = 0; c < 3; ++c) {
          size_t i = size_t((c + 1) % 3), j = size_t((c + 2) % 3);
          Big p(in[0][i]), q(in[1][j]), r(in[0][j]), s(in[1][i]);
          mpfr_mul(p.v, p.v, q.v, N);
          mpfr_mul(r.v, r.v, s.v, N);
          mpfr_sub(o[size_t(c)].v, p.v, r.v, N);
        }
      },
      {VecRange(2, -8, 8), VecWide(2)});
  crs.unit = Unit::Terms;
  crs.terms = [](const Inputs& in, Out& o) {
    for (int c = 0; c < 3; ++c) {
      size_t i = size_t((c + 1) % 3), j = size_t((c + 2) % 3);
      Big p(in[0][i]), q(in[1][j]), r(in[0][j]), s(in[1][i]);
      mpfr_mul(p.v, p.v, q.v, N);
      mpfr_mul(r.v, r.v, s.v, N);
      mpfr_abs(p.v, p.v, N);
      mpfr_abs(r.v, r.v, N);
      mpfr_add(o[size_t(c)].v, p.v, r.v, N);
    }
  };
  ops.push_back(std::move(crs));

  // lit (vs): (1, max(N.L, 0), N.L > 0 && N.H > 0 ? N.H^p : 0, 1), the power clamped to ±127.9961 (MSDocs lit)
  ops.push_back(Vector(
      "lit", 1, "lit r0, v0", 0xF,
      [](const Inputs& in, Out& o) {
        double nl = in[0][0], nh = in[0][1], p = std::clamp(in[0][3], -127.9961, 127.9961);
        mpfr_set_si(o[0].v, 1, N);
        Set(o[1], nl > 0 ? nl : 0);
        mpfr_set_zero(o[2].v, 1);
        if (nl > 0 && nh > 0) {
          Big b(nh), e(p);
          mpfr_pow(o[2].v, b.v, e.v, N);
        }
        mpfr_set_si(o[3].v, 1, N);
      },
      {{"N.L [-1, 1], N.H (0, 1], p [0, 100]",
        [](Rng& r, const Format& f, Inputs& in) {
          in[0] = {r.Uniform(-1, 1, f), r.Uniform(0, 1, f), 0, r.Uniform(0, 100, f)};
        }}},
      true));
  // dst (vs): (1, a.y * b.y, a.z, b.w)
  ops.push_back(Vector(
      "dst", 2, "dst r0, v0, v1", 0xF,
      [](const Inputs& in, Out& o) {
        mpfr_set_si(o[0].v, 1, N);
        Big a(in[0][1]), b(in[1][1]);
        mpfr_mul(o[1].v, a.v, b.v, N);
        Set(o[2], in[0][2]);
        Set(o[3], in[1][3]);
      },
      {VecRange(2, -8, 8), Vectors("full range", 2, [](Rng& r, const Format& f) { return r.Full(true, f); })}, true));
  ops.push_back(Componentwise(
      "sgn", 1,
      [](Big& o, const Big& a, const Big&, const Big&) { mpfr_set_si(o.v, mpfr_sgn(a.v) > 0 ? 1 : (mpfr_sgn(a.v) < 0 ? -1 : 0), N); },
      {Full(1), Edges(1)}, true));
  ops.back().text = "sgn r0, v0, r1, r2";  // vs_2_0+ sgn names two scratch temporaries
  return ops;
}

}  // namespace hlslc::accuracy

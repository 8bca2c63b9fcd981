#!/usr/bin/env python3
"""Differential checks: two ways of computing the same thing must agree; no expected values are written down.

  fold     constant folding against the VM: a pixel-shader expression over literal constants (folded by the
           compiler, the listing is one `def`) and the same expression over uniforms set with --const (computed by
           the VM at run time), both at ps_2_0; probes compared bit for bit (NaN equals NaN, -0 differs from +0).
  profile  the same shader at ps_2_0 and ps_3_0 (uniform expressions and if/else on the texture coordinate),
           probed at four pixels.
  opt      the same shader compiled with /Od and /O3 /Gfp (/Od implies /Gfp: both keep the same flow control)
           (-> bytecode, rendered with `hlslc render --ps x.bin`).
  asm      every golden listing (*.asm under samples/ and tests/): asm -> bytecode a; disasm a -> asm -> b; a == b.

Cases are generated from a seeded random generator (--seed, default 9; --cases scales the counts), so a failure
is reproducible: the report prints the shader, the constants and both results. Every comparison is exact, except
where the two sides run different instruction sequences that round differently (tolerance() below).

Expected failures: a mismatch counts as XFAIL (not a failure) only when every differing component is explained
by one of the KNOWN bugs below (each checks the values, not only the kind of case); anything else fails.
Once a bug is fixed its cases simply pass (the XFAIL count drops to 0): then remove its entry.

  python3 tests/diff/run.py --hlslc build/bin/hlslc [--only fold,opt] [--seed 9] [--cases 1.0] [-v]
"""
import json, argparse, concurrent.futures, itertools, math, os, pathlib, random, re, struct, subprocess, sys, tempfile

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent

# ---------------------------------------------------------------------------------------------- known defects
# Each: (name, description, predicate(case, component, a, b)) where a is the reference side (literal folding in
# `fold`, /Od in `opt`) and b the other. Keep this list short and exact; remove an entry when its bug is fixed.
# Empty now. The first runs (before 45b2143) had three, all fixed there:
#   pow(x, n), odd n, x < 0: folded |x|^n, run x*x*..*x     (case["pow_n"] odd, case["pow_base"][k] < 0, a == -b)
#   x * 0 folded to +0 (inf * 0 is NaN, -2 * 0 is -0)       (case["ident"] == "mul0")
#   x + 0 folded to x (-0 + 0 is +0)                          (case["ident"] == "add0")
KNOWN = []

# Documented policy, not defects: where hlslc deliberately gives up bit-exactness, each with its reason.
#   x + 0 folds to x as fxc folds it (compiler/opt/const_fold.cpp, docs/vm.md "signed zeros"): the run time then
#   keeps -0 where a literal -0 + 0 folds to +0. Only the sign of a zero may differ.
POLICY = [("add0_zero_sign", lambda case, k, a, b: case.get("ident") == "add0" and a == 0 and b == 0)]

# Where both sides legitimately run different instruction sequences, the results may differ by rounding. In
# units in the last place of float32; 0 (bit for bit) everywhere else.
#   opt, pow(x, n) with integer n: |n| ulp. At /O3 pow-expand computes x^n with up to |n|-1 multiplications
#   (square and multiply, an rcp for negative n), each rounding; at /Od the pow instruction rounds once.
#   (The folder computes what pow-expand computes, so `fold` compares pow bit for bit.)
def tolerance(case, part):
    if part == "opt" and case.get("kind") == "pow_int":
        return max(1, abs(case["pow_n"]))
    return 0

# ---------------------------------------------------------------------------------------------- numbers
def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]

def bits(x):
    return struct.unpack("<I", struct.pack("<f", x))[0]

def ulps(a, b):
    """Distance in float32 steps (same sign assumed for finite values); inf if the signs differ."""
    if math.isnan(a) or math.isnan(b):
        return 0 if math.isnan(a) and math.isnan(b) else math.inf
    if a == b:
        return 0 if math.copysign(1, a) == math.copysign(1, b) else 1
    if (a < 0) != (b < 0) or math.isinf(a) or math.isinf(b):
        return math.inf
    return abs(bits(abs(a)) - bits(abs(b)))

def same(a, b, tol=0):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if tol == 0:
        return bits(a) == bits(b)
    return ulps(a, b) <= tol

def const_text(v):
    """--const value (hlslc reads it with strtof; the first character must not be a letter)."""
    if math.isnan(v):
        return "+nan"
    if math.isinf(v):
        return "+inf" if v > 0 else "-inf"
    if v == 0:
        return "-0" if math.copysign(1, v) < 0 else "0"
    return "%.9g" % v

def literal(v):
    """HLSL float literal that reads back as exactly v."""
    if math.isinf(v):
        return "1e39" if v > 0 else "-1e39"
    if v == 0:
        return "-0.0" if math.copysign(1, v) < 0 else "0.0"
    s = "%.9g" % v
    if not any(c in s for c in ".e"):
        s += ".0"
    return s if v > 0 else "(" + s + ")"

def rand_value(rng, special=False):
    r = rng.random()
    if special and r < 0.35:
        return rng.choice([math.inf, -math.inf, -0.0, 0.0])
    r = rng.random()
    if r < 0.25:
        return float(rng.randint(-8, 8))
    if r < 0.45:
        return rng.choice([0.5, -0.5, 0.25, -0.25, 1.5, -1.5, 0.75, -2.5, 0.125, 3.0, -3.0])
    if r < 0.52:
        return rng.choice([0.0, -0.0])
    if r < 0.58:
        return rng.choice([1e20, -1e20, 1e-20, -3e-20, 65504.0, 1e-6, 16777216.0, 0.1])
    return f32(rng.uniform(-10, 10))

def rand_vec(rng, special=False):
    return [rand_value(rng, special) for _ in range(4)]

# ---------------------------------------------------------------------------------------------- expressions
# An expression is built over the float4 operands a, b, c. Each generator returns (text, info) where info tells
# the known-defect predicates what was generated.
def leaf(rng):
    return rng.choice(["a", "b", "c", "a.yzwx", "b.wzyx", "c.xxyy"])

def small_const(rng):
    return literal(rng.choice([2.0, 0.5, 3.0, -1.0, 0.25, 1.5, 10.0, -0.75]))

def gen_arith(rng, depth=None):
    depth = rng.randint(1, 3) if depth is None else depth
    if depth == 0:
        return leaf(rng)
    x, y = gen_arith(rng, depth - 1), gen_arith(rng, rng.randint(0, depth - 1))
    form = rng.choice(["({x} + {y})", "({x} - {y})", "({x} * {y})", "(-{x})", "({x} * {k})", "({x} + {k})",
                       "({x} * {y} + {z})"])
    return form.format(x=x, y=y, z=leaf(rng), k=small_const(rng))

UNARY = ["abs({x})", "frac({x})", "saturate({x})", "floor({x})", "ceil({x})", "sqrt(abs({x}))",
         "rsqrt(abs({x}) + 0.5)", "rcp({x})", "exp2(min({x}, 20.0))", "log2(abs({x}) + 0.25)", "exp(min({x}, 20.0))",
         "log(abs({x}) + 1.0)", "max({x}, -{x})", "step({x}, {y})", "normalize({x} + 0.125)", "length({x}).xxxx",
         "min({x}, {y})", "max({x}, {y})", "clamp({x}, -1.0, 2.0)", "lerp({x}, {y}, 0.25)", "lerp({x}, {y}, {z})",
         "({x} / {y})", "dot({x}, {y}).xxxx", "dot({x}.xyz, {y}.xyz).xxxx", "distance({x}, {y}).xxxx",
         "float4(cross({x}.xyz, {y}.xyz), 1.0)", "reflect({x}, {y})", "clamp({x}, {y}, {z})"]

def gen_case(rng, kind=None):
    """A case: {'kind', 'expr', 'vals': {a,b,c}, ...}."""
    kind = kind or rng.choice(["arith"] * 3 + ["unary"] * 5 + ["pow_int"] * 2 + ["pow_frac", "mul0", "add0", "ident"])
    vals = {n: rand_vec(rng) for n in "abc"}
    case = {"kind": kind, "vals": vals}
    if kind == "arith":
        case["expr"] = gen_arith(rng)
    elif kind == "unary":
        form = rng.choice(UNARY)
        inner = lambda: rng.choice([leaf(rng), leaf(rng), gen_arith(rng, 1)])
        case["expr"] = form.format(x=inner(), y=inner(), z=leaf(rng))
    elif kind == "pow_int":
        n = rng.choice([-3, -2, -1, 0, 1, 2, 3, 3, 4, 5, 7, 8])
        case["expr"] = "pow(a, %s)" % literal(float(n))
        case["pow_n"], case["pow_base"] = n, vals["a"]
    elif kind == "pow_frac":
        e = rng.choice([0.5, 1.5, 2.5, 0.25, 1.75, 2.2])
        case["expr"] = "pow(abs(a) + 0.25, %s)" % literal(e)
    elif kind in ("mul0", "add0"):
        vals["a"] = rand_vec(rng, special=True)
        form = rng.choice(["a * 0.0", "0.0 * a"] if kind == "mul0" else ["a + 0.0", "0.0 + a", "a - 0.0"])
        case["expr"] = form
        case["ident"], case["ident_x"] = kind, vals["a"]
    elif kind == "ident":
        vals["a"] = rand_vec(rng, special=True)
        case["expr"] = rng.choice(["a * 1.0", "-(-a)", "-a", "a * 2.0", "saturate(saturate(a))", "a + a", "a - a",
                                   "a * -1.0", "abs(-a)", "min(a, a)"])
    return case

UNIFORMS = "float4 a;\nfloat4 b;\nfloat4 c;\n"

def runtime_shader(expr):
    return UNIFORMS + "float4 main() : COLOR\n{\n  return %s;\n}\n" % expr

def folded_shader(expr, vals):
    decl = "".join("  float4 %s = float4(%s);\n" % (n, ", ".join(literal(x) for x in vals[n])) for n in "abc")
    return "float4 main() : COLOR\n{\n%s  return %s;\n}\n" % (decl, expr)

def branch_shader(rng):
    e1, e2 = gen_arith(rng, rng.randint(1, 2)), rng.choice(UNARY).format(x=leaf(rng), y=leaf(rng), z=leaf(rng))
    cond = rng.choice(["uv.x < 0.5", "uv.y >= 0.4", "uv.x * 2.0 > uv.y", "a.x > uv.y"])
    form = rng.choice([
        "  float4 r;\n  if (%(c)s) r = %(e1)s; else r = %(e2)s;\n  return r;\n",
        "  float4 r = %(e2)s;\n  if (%(c)s) r = r * %(e1)s;\n  return r;\n",
        "  float4 r = a;\n  for (int i = 0; i < 3; i++) r = r * 0.5 + %(e1)s;\n  return (%(c)s) ? r : %(e2)s;\n",
    ])
    body = form % {"c": cond, "e1": e1, "e2": e2}
    src = UNIFORMS + "float4 main(float2 uv : TEXCOORD0) : COLOR\n{\n" + body + "}\n"
    return src

# ---------------------------------------------------------------------------------------------- running hlslc
class Hlslc:
    def __init__(self, path, tmp):
        self.path, self.tmp = path, tmp
        self.env = dict(os.environ, NO_COLOR="1")
        self.counter = itertools.count()  # next() is atomic: the cases run on a thread pool

    def file(self, text, suffix):
        p = self.tmp / ("c%05d%s" % (next(self.counter), suffix))
        p.write_text(text)
        return p

    def run(self, args):
        return subprocess.run([self.path] + args, capture_output=True, text=True, env=self.env, timeout=60)

    def compile(self, src, profile, opt=None):
        """-> (bytecode path or None, stderr)"""
        f = self.file(src, ".hlsl")
        out = f.with_suffix("." + profile + (opt or "").replace("/", "_").replace(" ", "") + ".bin")
        args = ["/nologo", "/T", profile, "/E", "main"] + (opt.split() if opt else []) + [str(f), "/Fo", str(out)]
        p = self.run(args)
        return (out if p.returncode == 0 else None), p.stderr

    def render(self, shader, profile, vals, probes):
        """shader: HLSL text or a bytecode path -> ([rgba per probe] or None, stderr)"""
        target = str(shader) if isinstance(shader, pathlib.Path) else "%s:main" % self.file(shader, ".hlsl")
        args = ["render", "--ps", target, "-T", profile, "--quad", "--size", "4x4"]
        for n, v in sorted(vals.items()):
            args += ["--const", "%s=%s" % (n, ",".join(const_text(x) for x in v))]
        for x, y in probes:
            args += ["--probe", "%d,%d" % (x, y)]
        p = self.run(args)
        m = re.search(r"is not a parameter of the shaders \(they have: ([^)]*)\)", p.stderr)
        if p.returncode != 0 and m:
            # The optimiser removed an operand (a - a): bind only the parameters the code still has.
            have = [] if m.group(1) == "none" else m.group(1).split(", ")
            return self.render(shader, profile, {n: v for n, v in vals.items() if n in have}, probes)
        if p.returncode != 0:
            return None, p.stderr
        out = []
        for line in p.stdout.splitlines():
            if line.startswith("{"):
                # numbers, or the strings "nan", "inf", "-inf" (JSON has no literal for them)
                out.append([f32(float(t)) for t in json.loads(line)["rgba"]])
        return out, p.stderr

# ---------------------------------------------------------------------------------------------- comparing
class Report:
    def __init__(self, verbose):
        self.verbose = verbose
        self.counts = {}
        self.failures, self.xfails, self.skips = [], [], []

    def count(self, part, what):
        self.counts.setdefault(part, {}).setdefault(what, 0)
        self.counts[part][what] += 1

def compare(part, case, ra, rb, label_a, label_b, report, detail, tol=0, xfail_ok=True):
    """ra, rb: lists (per probe) of rgba. Returns 'pass' | 'xfail' | 'fail'."""
    unexplained, explained = [], set()
    for p, (va, vb) in enumerate(zip(ra, rb)):
        for k in range(4):
            if same(va[k], vb[k], tol) or any(pred(case, k, va[k], vb[k]) for _, pred in POLICY):
                continue
            why = [name for name, _, pred in KNOWN if xfail_ok and pred(case, k, va[k], vb[k])]
            if why:
                explained.update(why)
            else:
                unexplained.append((p, k, va[k], vb[k]))
    if not unexplained and not explained:
        report.count(part, "pass")
        return "pass"
    text = "%s\n  %s: %s\n  %s: %s\n%s" % (detail, label_a, ra, label_b, rb, "")
    if unexplained:
        diffs = ", ".join("probe %d .%s: %r vs %r" % (p, "xyzw"[k], a, b) for p, k, a, b in unexplained[:6])
        report.failures.append("[%s] %s\n  differs: %s" % (part, text, diffs))
        report.count(part, "FAIL")
        return "fail"
    report.xfails.append("[%s] known %s: %s" % (part, "+".join(sorted(explained)), detail.splitlines()[0]))
    report.count(part, "xfail")
    return "xfail"

def vals_text(vals):
    return " ".join("%s=%s" % (n, ",".join(const_text(x) for x in v)) for n, v in sorted(vals.items()))

# ---------------------------------------------------------------------------------------------- parts
def part_fold(h, rng, n, report, pool):
    cases = [gen_case(rng) for _ in range(n)]
    def one(case):
        expr = case["expr"]
        lit, _ = h.render(folded_shader(expr, case["vals"]), "ps_2_0", {}, [(1, 1)])
        rt, err = h.render(runtime_shader(expr), "ps_2_0", case["vals"], [(1, 1)])
        return case, lit, rt, err
    for case, lit, rt, err in pool.map(one, cases):
        detail = "%s  [%s]  %s" % (case["expr"], case["kind"], vals_text(case["vals"]))
        if lit is None or rt is None:
            report.skips.append("[fold] does not compile/render (%s): %s\n%s" % ("literal" if lit is None else "uniform", detail, err.strip()[:400]))
            report.count("fold", "skip")
            continue
        compare("fold", case, lit, rt, "folded ", "run-time", report, detail, tolerance(case, "fold"))

def part_profile(h, rng, n, report, pool):
    probes = [(0, 0), (3, 1), (1, 2), (2, 3)]
    jobs = []
    for i in range(n):
        if i % 2:
            case = gen_case(rng, rng.choice(["arith", "unary", "unary", "pow_int", "pow_frac"]))
            jobs.append((case, runtime_shader(case["expr"])))
        else:
            case = {"kind": "branch", "vals": {k: rand_vec(rng) for k in "abc"}}
            jobs.append((case, branch_shader(rng)))
    def one(job):
        case, src = job
        r2, e2 = h.render(src, "ps_2_0", case["vals"], probes)
        r3, e3 = h.render(src, "ps_3_0", case["vals"], probes)
        return case, src, r2, e2, r3, e3
    for case, src, r2, e2, r3, e3 in pool.map(one, jobs):
        detail = "%s\n  consts: %s" % (src.strip().replace("\n", "\n  "), vals_text(case["vals"]))
        if r3 is None:
            if r2 is None:
                report.skips.append("[profile] compiles at neither profile: %s\n%s" % (detail, e3.strip()[:300]))
                report.count("profile", "skip")
            else:
                report.failures.append("[profile] ps_2_0 compiles, ps_3_0 does not:\n  %s\n%s" % (detail, e3.strip()[:400]))
                report.count("profile", "FAIL")
            continue
        if r2 is None:  # ps_2_0's limits (slots, swizzles) are stricter: a legitimate difference
            report.skips.append("[profile] does not fit ps_2_0: %s\n%s" % (detail.splitlines()[0], e2.strip()[:300]))
            report.count("profile", "skip")
            continue
        compare("profile", case, r2, r3, "ps_2_0", "ps_3_0", report, detail, tolerance(case, "profile"),
                xfail_ok=False)

def part_opt(h, rng, n, report, pool):
    jobs = []
    for i in range(n):
        profile = "ps_2_0" if i % 3 else "ps_3_0"
        if i % 4 == 3:
            case = {"kind": "branch", "vals": {k: rand_vec(rng) for k in "abc"}}
            jobs.append((case, branch_shader(rng), profile))
        else:
            case = gen_case(rng)
            jobs.append((case, runtime_shader(case["expr"]), profile))
    probes = [(1, 1), (3, 2)]
    def one(job):
        case, src, profile = job
        bod, eod = h.compile(src, profile, "/Od")
        # /Od implies /Gfp (as in fxc): /O3 gets /Gfp too, so both keep the same ifs and only the optimiser differs
        bo3, eo3 = h.compile(src, profile, "/O3 /Gfp")
        rod = ro3 = None
        if bod:
            rod, eod = h.render(bod, profile, case["vals"], probes)
        if bo3:
            ro3, eo3 = h.render(bo3, profile, case["vals"], probes)
        return case, src, profile, rod, eod, ro3, eo3
    for case, src, profile, rod, eod, ro3, eo3 in pool.map(one, jobs):
        detail = "%s (%s)\n  consts: %s" % (src.strip().replace("\n", "\n  "), profile, vals_text(case["vals"]))
        if ro3 is None:
            if rod is None:
                report.skips.append("[opt] compiles at neither level: %s" % detail.splitlines()[0])
                report.count("opt", "skip")
            else:
                report.failures.append("[opt] /Od compiles and runs, /O3 does not:\n  %s\n%s" % (detail, eo3.strip()[:400]))
                report.count("opt", "FAIL")
            continue
        if rod is None:  # unoptimised code may exceed the profile's slots
            report.skips.append("[opt] /Od does not fit %s: %s\n%s" % (profile, detail.splitlines()[0], eod.strip()[:300]))
            report.count("opt", "skip")
            continue
        compare("opt", case, rod, ro3, "/Od", "/O3", report, detail, tolerance(case, "opt"))

def asm_sections(text):
    """A listing's shaders: an effect listing (fx_2_0) holds one per pass, each from its version line on."""
    lines, starts = text.splitlines(), []
    for i, line in enumerate(lines):
        if re.match(r"^\s*[vp]s_[0-9]_([0-9x]|sw)\s*$", line):
            starts.append(i)
    if len(starts) <= 1:
        return [text]
    return ["\n".join(lines[a:b]) + "\n" for a, b in zip(starts, starts[1:] + [len(lines)])]

def part_asm(h, report):
    # Golden listings only: tests/fuzz/corpus holds assembly that once broke the round trip on purpose.
    listings = sorted(p for d in ("samples", "tests") for p in (ROOT / d).rglob("*.asm")
                      if (ROOT / "tests" / "fuzz") not in p.parents)
    for f in listings:
        rel = f.relative_to(ROOT)
        sections = asm_sections(f.read_text())
        for i, text in enumerate(sections):
            name = "%s[%d]" % (rel, i) if len(sections) > 1 else str(rel)
            src = f if len(sections) == 1 else h.file(text, ".asm")
            stem = "asm_%s_%d" % (f.name, i)
            a, b_asm, b = h.tmp / (stem + ".a.bin"), h.tmp / (stem + ".b.asm"), h.tmp / (stem + ".b.bin")
            p = h.run(["asm", str(src), "-o", str(a)])
            if p.returncode != 0:
                report.failures.append("[asm] %s does not assemble:\n%s" % (name, p.stderr.strip()[:400]))
                report.count("asm", "FAIL")
                continue
            p = h.run(["disasm", str(a)])
            if p.returncode != 0:
                report.failures.append("[asm] %s: its bytecode does not disassemble:\n%s" % (name, p.stderr.strip()[:400]))
                report.count("asm", "FAIL")
                continue
            b_asm.write_text(p.stdout)
            p = h.run(["asm", str(b_asm), "-o", str(b)])
            if p.returncode != 0:
                report.failures.append("[asm] %s: the disassembly does not assemble:\n%s\n%s" %
                                       (name, p.stderr.strip()[:400], b_asm.read_text()[:1500]))
                report.count("asm", "FAIL")
                continue
            if a.read_bytes() != b.read_bytes():
                report.failures.append("[asm] %s: asm -> disasm -> asm changes the bytes (%d vs %d bytes)\n%s" %
                                       (name, a.stat().st_size, b.stat().st_size, b_asm.read_text()[:1500]))
                report.count("asm", "FAIL")
                continue
            report.count("asm", "pass")

def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("--seed", type=int, default=9)
    ap.add_argument("--cases", type=float, default=1.0, help="scale the number of generated cases")
    ap.add_argument("--only", default="fold,profile,opt,asm")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args()
    parts = set(a.only.split(","))
    h = Hlslc(str(pathlib.Path(a.hlslc).resolve()), pathlib.Path(tempfile.mkdtemp(prefix="hlslc-diff-")))
    report = Report(a.verbose)
    n = lambda base: max(1, int(base * a.cases))
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        # One generator per part, so that --only reproduces the same cases.
        if "fold" in parts:
            part_fold(h, random.Random(a.seed * 1000 + 1), n(240), report, pool)
        if "profile" in parts:
            part_profile(h, random.Random(a.seed * 1000 + 2), n(80), report, pool)
        if "opt" in parts:
            part_opt(h, random.Random(a.seed * 1000 + 3), n(160), report, pool)
    if "asm" in parts:
        part_asm(h, report)
    if a.verbose:
        for s in report.skips:
            print("SKIP " + s)
    for x in report.xfails:
        print("XFAIL " + x)
    for f in report.failures:
        print("FAIL " + f + "\n")
    for part, c in report.counts.items():
        print("%-8s %s" % (part, ", ".join("%s %d" % kv for kv in sorted(c.items()))))
    print("known defects (XFAIL only when the values show exactly these):")
    for name, desc, _ in KNOWN:
        print("  %-20s %s" % (name, desc))
    if report.failures:
        print("%d differential failures (seed %d)" % (len(report.failures), a.seed))
        return 1
    print("all differential checks agree (seed %d)" % a.seed)
    return 0

if __name__ == "__main__":
    sys.exit(main())

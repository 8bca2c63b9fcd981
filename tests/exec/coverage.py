#!/usr/bin/env python3
"""Intrinsic probe coverage: for every intrinsic in the tables (kCore in compiler/sema/intrinsics.cpp, kMath in
intrinsics_math.cpp, kTex in intrinsics_tex.cpp), the profiles at which some executed probe in tests/exec calls it.

A shader block counts when it has at least one probe (blocks marked `fail` are counted separately, as negative
tests). A call is the intrinsic's name followed by `(` in the block's source, comments stripped. Profiles are
grouped into the columns below (ps_1_x: any of ps_1_1..ps_1_4; ps_2_x: ps_2_a/ps_2_b count as ps_2_0's column).

  python3 tests/exec/coverage.py              the table and the gaps (always exits 0)
  python3 tests/exec/coverage.py --only core  one table (core, math, tex)
  python3 tests/exec/coverage.py --check core exit 1 when an intrinsic of that table lacks a probe at
                                              ps_2_0, ps_3_0, vs_2_0 or vs_3_0 (clip: pixel profiles only;
                                              ddx/ddy/fwidth: ps_3_0 only; tex*: their pixel profiles only);
                                              --check all: every table
  python3 tests/exec/coverage.py --check-restrictions
                                              exit 1 when a profile restriction has no negative test: every
                                              column where an intrinsic is not available ('.' in the table), and
                                              ps_2_0 itself for tex*grad, ddx, ddy and fwidth (ps_2_a has them)
  python3 tests/exec/coverage.py --markdown   the tables as markdown, each cell naming the test files (the
                                              Coverage section of docs/language.md)
  python3 tests/exec/coverage.py --check-docs exit 1 when a test the syntax coverage table of docs/language.md
                                              cites (between <!-- coverage-syntax --> markers) is missing or
                                              does not contain the row's text (one of its `code` spans)

Negative tests are `fail` blocks of tests/exec/*.shader_test (at each of their profiles) and tests/errors/*.hlsl
(at the profile of their `// flags: /T ...` line): an errors file counts for the one table intrinsic it calls, or,
when it calls several, for those its name spells (x4532_tex2dlod_ps20: tex2Dlod).
"""
import argparse, pathlib, re, sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
import shader_test  # noqa: E402

TABLES = {"core": ("compiler/sema/intrinsics.cpp", "kCore"), "math": ("compiler/sema/intrinsics_math.cpp", "kMath"),
          "tex": ("compiler/sema/intrinsics_tex.cpp", "kTex")}
COLUMNS = ["ps_1_x", "ps_2_0", "ps_3_0", "vs_1_1", "vs_2_0", "vs_3_0"]
# The non-sampling intrinsics the ps_1_x code generator maps (at ps_1_1 or ps_1_4, for some argument shape); the
# other P::Any rows are X4532 there (tests/errors/x4532_*_ps1?). Measured with hlslc, update when codegen grows.
PS1_MAPPED = {"abs", "clamp", "max", "min", "dot", "lerp", "mul", "reflect", "saturate", "step", "radians", "sign",
              "mad", "dst", "faceforward", "determinant", "degrees",
              "any", "clip"}
# Of those, the ones ps_1_1 cannot do (any needs cmp, ps_1_2 and later; clip a texkill of a temporary, ps_1_4):
# each needs a negative
# test at ps_1_1 itself.
PS14_ONLY = {"any", "clip"}


def table_rows(path, var):
    """(name, profile rule) of every row of `constexpr IntrinsicDef <var>[] = { ... };`."""
    text = (ROOT / path).read_text()
    m = re.search(r"IntrinsicDef\s+" + var + r"\[\]\s*=\s*\{(.*?)\n\};", text, re.S)
    if not m:
        sys.exit(f"coverage.py: table {var} not found in {path}")
    return re.findall(r"\{\s*\"(\w+)\"\s*,[^,]*,[^,]*,[^,]*,\s*P::(\w+)", m.group(1))


def applies(table, name, rule):
    """The columns where the intrinsic compiles (the table's profile rule, plus the restrictions codegen enforces:
    clip is pixel-only, sampling in a vertex shader needs vs_3_0 and tex*lod, derivatives need ps_2_a/ps_3_0)."""
    cols = [c for c in COLUMNS if not (c == "ps_1_x" and (rule == "NoPs1" or name not in PS1_MAPPED))]
    if name == "clip":
        cols = [c for c in cols if c.startswith("ps")]  # ps_1_x: ps_1_4 only (PS14_ONLY)
    if table == "tex":
        if name in ("ddx", "ddy", "fwidth") or name.endswith("grad"):
            return ["ps_2_0", "ps_3_0"]  # ps_2_0's column includes ps_2_a
        if name.endswith("lod"):
            return ["ps_3_0", "vs_3_0"]
        return [c for c in ("ps_1_x", "ps_2_0", "ps_3_0") if not (c == "ps_1_x" and name.endswith(("bias", "proj")))]
    return cols


def column(profile):
    if profile.startswith("ps_1_"):
        return "ps_1_x"
    if profile.startswith("ps_2_"):
        return "ps_2_0"
    return profile if profile in COLUMNS else None


def strip_comments(src):
    return re.sub(r"//[^\n]*|/\*.*?\*/", "", src, flags=re.S)


def scan(names):
    """{name: {column: probe count}}, {name: {column: set of negative tests}}, {name: {column: set of files}},
    {name: set of exact profiles with a negative test}."""
    hits = {n: {} for n in names}
    neg = {n: {} for n in names}
    files = {n: {} for n in names}
    negprof = {n: set() for n in names}
    pats = {n: re.compile(r"(?<![\w.])" + n + r"\s*\(") for n in names}
    for f in sorted(HERE.glob("*.shader_test")):
        for blk in shader_test.shader_blocks(f):
            src = strip_comments(blk["source"])
            probes = shader_test.probe_count(blk)
            for n, p in pats.items():
                if not p.search(src):
                    continue
                for prof in blk["profiles"]:
                    col = column(prof)
                    if col is None:
                        continue
                    if blk["fail_code"]:
                        neg[n].setdefault(col, set()).add(f"exec/{f.name}#{blk['index']}")
                        negprof[n].add(prof)
                    elif probes:
                        hits[n][col] = hits[n].get(col, 0) + probes
                        files[n].setdefault(col, set()).add(f"exec/{f.name}")
    for f in sorted((ROOT / "tests/errors").glob("*.hlsl")):
        text = f.read_text(errors="replace")
        m = re.search(r"/T\s+(\w+)", text.splitlines()[0] if text else "")
        if not m:
            continue
        src = strip_comments(text)
        called = [n for n, p in pats.items() if p.search(src)]
        tokens = set(f.stem.lower().split("_"))
        if len(called) > 1:
            called = [n for n in called if n.lower() in tokens]
        for n in called:
            col = column(m.group(1))
            if col:
                neg[n].setdefault(col, set()).add(f"errors/{f.name}")
                negprof[n].add(m.group(1))
    return hits, neg, files, negprof


def restrictions(table, name, rule):
    """The (column, exact profile or None) pairs where the intrinsic is not available: each needs a negative test."""
    out = [(c, None) for c in COLUMNS if c not in applies(table, name, rule)]
    if table == "tex" and (name in ("ddx", "ddy", "fwidth") or name.endswith("grad")):
        out.append(("ps_2_0", "ps_2_0"))
    if name in PS14_ONLY:
        out.append(("ps_1_x", "ps_1_1"))
    return out


def required(table, name):
    """The columns where the --check gate wants a probe."""
    if table == "tex":
        return ["ps_3_0"] if name in ("ddx", "ddy", "fwidth") or name.endswith(("lod", "grad")) else ["ps_2_0", "ps_3_0"]
    if name == "clip":
        return ["ps_2_0", "ps_3_0"]
    return ["ps_2_0", "ps_3_0", "vs_2_0", "vs_3_0"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", choices=sorted(TABLES))
    ap.add_argument("--check", choices=sorted(TABLES) + ["all"])
    ap.add_argument("--check-restrictions", action="store_true")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--check-docs", action="store_true")
    a = ap.parse_args()
    if a.check_docs:
        return check_docs()
    missing_required, missing_neg = [], []
    for table, (path, var) in TABLES.items():
        if a.only and table != a.only:
            continue
        rows = table_rows(path, var)
        names = [n for n, _ in rows]
        rule = dict(rows)
        hits, neg, files, negprof = scan(names)
        for n in names:
            for col, prof in restrictions(table, n, rule[n]):
                if (prof is None and col not in neg[n]) or (prof is not None and prof not in negprof[n]):
                    missing_neg.append(f"{n} at {prof or col}")
        if a.markdown:
            markdown(table, var, path, names, rule, hits, neg, files)
            continue
        print(f"== {var} ({path}): {len(names)} intrinsics; probe counts per profile, '-' none, '.' not available"
              f" at that profile, (n:...) negative blocks")
        print(f"{'':18}" + "".join(f"{c:>8}" for c in COLUMNS))
        gaps = []
        for n in names:
            ok = applies(table, n, rule[n])
            row = "".join(f"{hits[n].get(c, 0) or ('-' if c in ok else '.'):>8}" for c in COLUMNS)
            negs = " (n:" + ",".join(c for c in COLUMNS if c in neg[n]) + ")" if neg[n] else ""
            print(f"{n:18}{row}{negs}")
            miss = [c for c in ok if c not in hits[n]]
            if miss:
                gaps.append(f"  {n}: no probe at {', '.join(miss)}")
            if a.check in (table, "all"):
                missing_required += [f"{n} at {c}" for c in required(table, n) if c not in hits[n]]
        print(f"gaps ({len(gaps)} intrinsics):")
        print("\n".join(gaps) if gaps else "  none")
        print()
    if a.markdown:
        return 0
    status = 0
    if missing_required:
        print(f"--check {a.check}: missing required probes: " + "; ".join(missing_required))
        status = 1
    if missing_neg and (a.check_restrictions or not a.check):
        print(f"restrictions without a negative test ({len(missing_neg)}): " + "; ".join(missing_neg))
        status = 1 if a.check_restrictions else status
    return status


REF = re.compile(r"\b(exec7?|golden|errors|reflect|unit|cli|fit)/([\w.]+?)(?:#(\d+)(?:-(\d+))?)?(?=[,;\s|)]|$)")


def ref_texts(kind, name, first, last):
    """The texts a reference names: exec blocks' sources, or a file's content. None when it does not exist."""
    if kind in ("exec", "exec7"):
        f = ROOT / "tests" / kind / f"{name}.shader_test"
        if not f.exists():
            return None
        blocks = shader_test.shader_blocks(f)
        if first is None:
            return [f.read_text()]
        lo, hi = int(first), int(last or first)
        if hi > len(blocks) or lo < 1:
            return None
        return [blocks[i - 1]["source"] for i in range(lo, hi + 1)]
    f = ROOT / "tests" / kind / name
    return [f.read_text(errors="replace")] if f.exists() else None


def check_docs():
    text = (ROOT / "docs/language.md").read_text()
    m = re.search(r"<!-- coverage-syntax -->(.*?)<!-- /coverage-syntax -->", text, re.S)
    if not m:
        print("docs/language.md: no <!-- coverage-syntax --> section")
        return 1
    bad, rows = [], 0
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or set(cells[0]) <= set("-: ") or cells[0] == "Item":
            continue
        rows += 1
        want = re.findall(r"`([^`]+)`", cells[2])
        want = ["\ufeff" if w == "U+FEFF" else w for w in want]
        refs = REF.findall(cells[1])
        if not refs:
            bad.append(f"{cells[0]}: cites no test")
        for kind, name, first, last in refs:
            label = f"{kind}/{name}" + (f"#{first}" if first else "") + (f"-{last}" if last else "")
            texts = ref_texts(kind, name, first or None, last or None)
            if texts is None:
                bad.append(f"{cells[0]}: {label} does not exist")
                continue
            for t in texts:
                if want and not any(w in t for w in want):
                    bad.append(f"{cells[0]}: {label} contains none of {want}")
                    break
    for b in bad:
        print("docs/language.md coverage:", b)
    print(f"{rows} rows checked, {len(bad)} problems")
    return 1 if bad else 0


def short(f):
    """exec/intrinsics_math.shader_test -> intrinsics_math; errors/x4532_sin_ps11.hlsl -> x4532_sin_ps11."""
    base = f.split("/", 1)[1]
    return base.replace(".shader_test", "").replace(".hlsl", "")


def markdown(table, var, path, names, rule, hits, neg, files):
    print(f"**{var}** (`{path}`)\n")
    print("| intrinsic | " + " | ".join(COLUMNS) + " |")
    print("|---|" + "---|" * len(COLUMNS))
    for n in names:
        ok = applies(table, n, rule[n])
        cells = []
        for c in COLUMNS:
            pos = ", ".join(sorted(short(f) for f in files[n].get(c, ())))
            negs = ", ".join(sorted(short(f) for f in neg[n].get(c, ())))
            if c in ok:
                cell = pos or "**none**"
                if negs:
                    cell += f"; fails: {negs}"
            else:
                cell = f"fails: {negs}" if negs else "**no negative**"
            cells.append(cell)
        print(f"| {n} | " + " | ".join(cells) + " |")
    print()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Golden tests for hlslc.

  samples: every line of tests/golden/samples.list compiles an entry point (or a whole effect with fx_2_0);
           the listing must equal <input>.<entry>.<profile>.asm and the diagnostics <...>.diag, next to the input.
           The /Fo bytecode must disassemble (hlslc disasm) to the listing's instructions.
  errors:  every tests/errors/*.hlsl names its flags on line 1 ("// flags: ..."); its diagnostics must equal
           <file>.expected.diag. A failing case must exit non-zero and leave an existing /Fo file untouched.

  run.py --hlslc build/bin/hlslc [--update]     (--update rewrites the expectations; review them with git diff)
"""
import argparse, difflib, os, pathlib, shlex, subprocess, sys, tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]

def run(hlslc, args, cwd):
    env = dict(os.environ, NO_COLOR="1")
    p = subprocess.run([hlslc] + args, cwd=cwd, capture_output=True, text=True, env=env, timeout=60)
    return p.returncode, p.stdout, p.stderr

def compare(path, actual, update, failures):
    path = pathlib.Path(path)
    if update:
        if actual:
            path.write_text(actual)
        elif path.exists():
            path.unlink()
        return
    expected = path.read_text() if path.exists() else ""
    if expected != actual:
        diff = "".join(difflib.unified_diff(expected.splitlines(True), actual.splitlines(True),
                                            str(path) + " (expected)", "actual"))
        failures.append(f"{path.relative_to(ROOT)}: mismatch\n{diff}")

def body(listing):
    lines = [l for l in listing.splitlines() if l.startswith("    ")]
    return lines

def cli_tests(hlslc, tmp, update, failures):
    """The command line: prefixes, glued values, paths, response files, formats, output files."""
    n = 0
    def check(name, cond, detail=""):
        nonlocal n
        n += 1
        if not cond:
            failures.append(f"cli: {name} {detail}")
    ref = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "samples/phong.fx"], ROOT)
    check("reference compile", ref[0] == 0, ref[2])
    listing = lambda out: out.split("//\n", 3)[-1]  # drop the header that echoes the command line
    for args in (["/Tps_2_0", "/EPS", "samples/phong.fx"], ["-T", "ps_2_0", "-E", "PS", "samples/phong.fx"],
                 ["-Tps_2_0", "-EPS", "--", "samples/phong.fx"], ["/T:ps_2_0", "/E:PS", "samples/phong.fx"]):
        r = run(hlslc, args, ROOT)
        check(" ".join(args), r[0] == 0 and listing(r[1]) == listing(ref[1]), r[2])
    absolute = str(ROOT / "samples/phong.fx")
    out = tmp / "abs.bin"
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", absolute, "/Fo", str(out)], tmp)
    check("absolute paths as file arguments", r[0] == 0 and out.exists() and out.stat().st_size > 0, r[2])
    rsp = tmp / "args.rsp"
    rsp.write_text(f'/T ps_2_0\n/E PS\n"{absolute}"\n')
    r = run(hlslc, ["@" + str(rsp)], tmp)
    check("@responsefile", r[0] == 0 and listing(r[1]) == listing(ref[1]), r[2])
    r = run(hlslc, ["--version"], ROOT)
    check("--version", r[0] == 0 and r[1].startswith("hlslc "))
    r = run(hlslc, ["--help"], ROOT)
    check("--help", r[0] == 0 and "/Fo" in r[1])
    r = run(hlslc, ["/T", "ps_2_0", "--no-such-option", "samples/phong.fx"], ROOT)
    check("unknown option exits 2", r[0] == 2 and "unknown option" in r[2])
    r = run(hlslc, ["/E", "PS", "samples/phong.fx"], ROOT)
    check("missing /T", r[0] == 2 and "target profile" in r[2])
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "samples/nope.fx"], ROOT)
    check("missing input file", r[0] == 1 and "X1507" in r[2])
    # /WX turns the X3206 warnings into errors and writes nothing
    out = tmp / "wx.asm"
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "/WX", "samples/phong.fx", "/Fc", str(out)], ROOT)
    check("/WX", r[0] == 1 and "error X3206" in r[2] and not out.exists(), r[2])
    # colour never without a terminal, never with NO_COLOR even when forced
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "--color=always", "samples/phong.fx"], ROOT)
    check("NO_COLOR wins", "\x1b[" not in r[2])
    # machine-readable diagnostics
    r = run(hlslc, ["/T", "ps_1_1", "/E", "PS", "--diagnostics-format=json", "samples/phong.fx"], ROOT)
    try:
        import json
        diags = json.loads(r[2])
        check("json diagnostics", r[0] == 1 and any(d["code"] == "X4532" and d["line"] == 33 for d in diags))
    except ValueError as e:
        check("json diagnostics parse", False, str(e) + r[2])
    r = run(hlslc, ["/T", "ps_1_1", "/E", "PS", "--diagnostics-format=clang", "samples/phong.fx"], ROOT)
    n += 1
    compare(ROOT / "tests/cli/phong_ps11.clang.diag", r[2], update, failures)
    # /P preprocesses, /Fh writes a header named by /Vn, /Gpp marks _pp
    r = run(hlslc, ["/P", str(tmp / "pp.fx"), "/D", "LIGHTS=2", "tests/cli/pp_input.fx"], ROOT)
    check("/P", r[0] == 0, r[2])
    n += 1
    compare(ROOT / "tests/cli/pp_input.fx.expected.pp", (tmp / "pp.fx").read_text() if (tmp / "pp.fx").exists() else "", update, failures)
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "/Gpp", "samples/diffuse.fx", "/Fh", str(tmp / "d.h"), "/Vn", "g_Diffuse"], ROOT)
    check("/Fh /Vn /Gpp", r[0] == 0 and (tmp / "d.h").exists(), r[2])
    if (tmp / "d.h").exists():
        text = (tmp / "d.h").read_text()
        check("/Fh content", "const BYTE g_Diffuse[] =" in text and "mad_pp" in text and text.startswith("#if 0"))
    return n

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("--update", action="store_true")
    a = ap.parse_args()
    hlslc = str(pathlib.Path(a.hlslc).resolve())
    failures, count = [], 0
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="hlslc-golden-"))

    for line in (ROOT / "tests/golden/samples.list").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        src, entry, profile = line.split()
        count += 1
        stem = f"{src}.{entry if entry != '-' else 'all'}.{profile}"
        args = ["/T", profile] + ([] if entry == "-" else ["/E", entry]) + [src]
        rc, out, err = run(hlslc, args, ROOT)
        compare(ROOT / (stem + ".asm"), out, a.update, failures)
        compare(ROOT / (stem + ".diag"), err, a.update, failures)
        if rc == 0 and entry != "-":
            obj = tmp / "out.bin"
            rc2, _, err2 = run(hlslc, args + ["/Fo", str(obj)], ROOT)
            rc3, dis, err3 = run(hlslc, ["disasm", str(obj)], ROOT)
            if rc2 or rc3 or body(dis) != body(out):
                failures.append(f"{stem}: disasm of /Fo differs from the listing\n" + "\n".join(
                    difflib.unified_diff(body(out), body(dis), "listing", "disasm", lineterm="")) + err2 + err3)
            # the listing assembles back to the same bytes, less the constant table
            asm_in, asm_out = tmp / "l.asm", tmp / "l.bin"
            asm_in.write_text(out)
            rc4, _, err4 = run(hlslc, ["asm", str(asm_in), "-o", str(asm_out)], ROOT)
            rc5, dis2, _ = run(hlslc, ["disasm", str(asm_out)], ROOT) if rc4 == 0 else (1, "", "")
            if rc4 or rc5 or body(dis2) != body(out):
                failures.append(f"{stem}: asm -> bin -> asm round trip differs\n{err4}")

    for case in sorted((ROOT / "tests/errors").glob("*.hlsl")):
        count += 1
        first = case.read_text().splitlines()[0]
        flags = shlex.split(first.split("flags:", 1)[1]) if "flags:" in first else []
        obj = tmp / "existing.bin"
        obj.write_text("sentinel")
        rc, out, err = run(hlslc, flags + [case.name, "/Fo", str(obj)], case.parent)
        compare(str(case) + ".expected.diag", err, a.update, failures)
        failing = "error X" in err
        if failing and rc == 0:
            failures.append(f"{case.name}: reported an error but exited 0")
        if failing and obj.read_text() != "sentinel":
            failures.append(f"{case.name}: failed but touched the existing output file")
        if not failing and rc != 0:
            failures.append(f"{case.name}: no error reported but exited {rc}")

    # fit reports: every sample, the 65-slot boundary shader, and one device
    fits = [(["fit", str(f.relative_to(ROOT))], f.with_suffix(f.suffix + ".fit")) for f in sorted((ROOT / "samples").glob("*.fx"))]
    fits.append((["fit", "tests/fit/slots65.hlsl", "-E", "main", "--stage", "ps"], ROOT / "tests/fit/slots65.hlsl.fit"))
    fits.append((["fit", "samples/phong.fx", "--caps", "profiles/caps/ati_radeon_9700.toml"], ROOT / "tests/fit/phong.radeon9700.fit"))
    fits.append((["fit", "--profiles"], ROOT / "tests/fit/profiles.txt"))
    for args, golden in fits:
        count += 1
        rc, out, err = run(hlslc, args, ROOT)
        if rc != 0:
            failures.append(f"{' '.join(args)}: exit {rc}\n{err}")
        compare(golden, out, a.update, failures)
    rc, out, err = run(hlslc, ["fit", "samples/phong.fx", "--json"], ROOT)
    count += 1
    try:
        import json as _json
        doc = _json.loads(out)
        ps = [e for e in doc if e["stage"] == "pixel"][0]
        rows = {r["profile"]: r for r in ps["profiles"]}
        ok = (ps["lowest"] == "ps_2_0" and rows["ps_2_0"]["fits"] and rows["ps_2_0"]["slots"] == 22 and
              all(not rows[p]["fits"] and "X4532" in rows[p]["reason"] for p in ("ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4")))
        if not ok:
            failures.append("fit --json: unexpected content\n" + out)
    except Exception as e:  # noqa: BLE001 - report any parse problem as a failure
        failures.append(f"fit --json: {e}\n{out}")

    count += cli_tests(hlslc, tmp, a.update, failures)

    for f in failures:
        print("FAIL:", f)
    passed = count - len(failures)
    print(f"{max(passed, 0)} passed, {len(failures)} failed")
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())

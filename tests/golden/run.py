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

    for f in failures:
        print("FAIL:", f)
    passed = count - len(failures)
    print(f"{max(passed, 0)} passed, {len(failures)} failed")
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())

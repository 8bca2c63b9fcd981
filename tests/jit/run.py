#!/usr/bin/env python3
"""The JIT against the interpreter over the execution and image tests (ctest jit; HLSLC_JIT=ON builds only).

Every [test] block of tests/exec/*.shader_test (each profile) and every samples/*.toml scene (at 256x256, as
tests/images renders them) is rendered with `hlslc render ... --jit-check`, which draws on the interpreter and on
the JIT and compares every float of every target (colour, depth, extra render targets) by its bits, and the
instruction counts. Each case must be identical; the JIT must have run at least one program in every case whose
profile it compiles (ps_1_x runs on the interpreter).

  run.py --hlslc build/bin/hlslc
"""
import argparse, json, os, pathlib, subprocess, sys, tempfile

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "tests" / "exec"))
from shader_test import parse  # noqa: E402  (the exec tests' own file format, tests/exec/shader_test.py)


def check(cmd, what, failures, totals, expect_jit):
    p = subprocess.run(cmd + ["--jit-check"], capture_output=True, text=True, env=dict(os.environ, NO_COLOR="1"))
    lines = [l for l in p.stdout.splitlines() if l.startswith('{"jit_identical"')]
    if not lines:
        failures.append(f"{what}: no comparison (rc={p.returncode})\n{p.stderr}")
        return
    j = json.loads(lines[-1])
    totals["cases"] += 1
    totals["floats"] += j["floats"]
    totals["jit"] += j["jit_programs"]
    totals["interpreter"] += len(j["interpreter_programs"])
    totals["nan"] += j["nan_payloads_differing"]
    for why in j["interpreter_programs"]:
        totals["why"].add(why)
    if not j["jit_identical"]:
        failures.append(f"{what}: the JIT differs from the interpreter: {j}")
    elif expect_jit and j["jit_programs"] == 0:
        failures.append(f"{what}: the JIT ran no program: {j['interpreter_programs']}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    a = ap.parse_args()
    hlslc = str(pathlib.Path(a.hlslc).resolve())
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="hlslc-jit-"))
    failures, totals = [], {"cases": 0, "floats": 0, "jit": 0, "interpreter": 0, "nan": 0, "why": set()}
    for f in sorted((ROOT / "tests" / "exec").glob("*.shader_test")):
        src, profiles, n = None, [], 0
        for b in parse(f):
            if b["kind"] == "pixel shader":
                args = b["args"]
                if args and args[0] == "fail":
                    src = None
                    continue
                profiles = args or ["ps_2_0"]
                n += 1
                src = tmp / f"{f.stem}_{n}.hlsl"
                src.write_text("\n".join(b["lines"]))
                continue
            if b["kind"] != "test" or src is None:
                continue
            size, extra = "4x4", []
            for line in b["lines"]:
                s = line.strip()
                if s.startswith("size"):
                    size = s.split()[1]
                elif s.startswith("const"):
                    extra += ["--const", s.split(None, 1)[1].replace(" ", "")]
                elif s.startswith("texture"):
                    extra += ["--texture", s.split(None, 1)[1].replace(" ", "")]
            for prof in profiles:
                cmd = [hlslc, "render", "--ps", f"{src}:main", "-T", prof, "--quad", "--size", size] + extra
                check(cmd, f"{f.name} [{prof}] block {n}", failures, totals, not prof.startswith("ps_1"))
    for scene in sorted((ROOT / "samples").glob("*.toml")):
        check([hlslc, "render", str(scene), "--size", "256x256"], scene.name, failures, totals, True)
    for m in failures:
        print("FAIL:", m)
    print(f"{totals['cases'] - len(failures)} identical, {len(failures)} failed; {totals['floats']} floats compared; "
          f"programs on the JIT {totals['jit']}, left to the interpreter {totals['interpreter']}; NaNs of another "
          f"sign or payload {totals['nan']}")
    for why in sorted(totals["why"]):
        print("  on the interpreter:", why)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

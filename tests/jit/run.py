#!/usr/bin/env python3
"""The JIT against the interpreter over the execution and image tests (ctest jit; HLSLC_JIT=ON builds only).

Every [test] block of tests/exec/*.shader_test (each profile; pixel and vertex shaders) and every samples/*.toml
scene (at 256x256, as tests/images renders them) is rendered with `hlslc render ... --jit-check`, which draws on the interpreter and on
the JIT and compares every float of every target (colour, depth, extra render targets) by its bits, and the
instruction counts. Each case must be identical; the JIT must have run at least one program in every case whose
profile it compiles (ps_1_x runs on the interpreter).

  run.py --hlslc build/bin/hlslc
"""
import argparse, json, os, pathlib, subprocess, sys, tempfile

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "tests" / "exec"))
from shader_test import PASS_PS, shader_blocks  # noqa: E402  (the exec tests' own file format, tests/exec/shader_test.py)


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
    totals["fused"] += 1 if j.get("jit_fragment_stages", 0) else 0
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
    failures, totals = [], {"fused": 0, "cases": 0, "floats": 0, "jit": 0, "interpreter": 0, "nan": 0, "why": set()}
    for f in sorted((ROOT / "tests" / "exec").glob("*.shader_test")):
        # (pixel shaders and, since the exec format has them, vertex shaders: drawn on the quad with tests/exec's
        # pass-through pixel shader, as tests/exec/shader_test.py runs them)
        for blk in shader_blocks(f):
            if blk["fail_code"]:
                continue
            src = tmp / f"{f.stem}_{blk['index']}.hlsl"
            src.write_text(blk["source"])
            for t in blk["tests"]:
                w, h = t["size"]
                extra = []
                for c in t["consts"]:
                    extra += ["--const", c]
                for tx in t["textures"]:
                    extra += ["--texture", tx]
                for prof in blk["profiles"]:
                    if blk["stage"] == "ps":
                        cmd = [hlslc, "render", "--ps", f"{src}:main", "-T", prof]
                    else:
                        psrc = tmp / f"{f.stem}_{blk['index']}.{t['output']}.ps.hlsl"
                        psrc.write_text(PASS_PS.format(sem=t["output"]))
                        cmd = [hlslc, "render", "--vs", f"{src}:main", "--vs-profile", prof, "--ps", f"{psrc}:main",
                               "-T", "ps_3_0" if prof.startswith("vs_3") else "ps_2_0"]
                    cmd += ["--quad", "--size", f"{w}x{h}"] + extra
                    check(cmd, f"{f.name} [{prof}] block {blk['index']}", failures, totals, not prof.startswith("ps_1"))
    for scene in sorted((ROOT / "samples").glob("*.toml")):
        check([hlslc, "render", str(scene), "--size", "256x256"], scene.name, failures, totals, True)
    # the fused fragment stage (vm/exec/engine.h FragmentLayout) must have drawn most cases' pixels
    if totals["fused"] < totals["cases"] // 2:
        failures.append(f"the fused fragment stage ran in only {totals['fused']} of {totals['cases']} cases")
    for m in failures:
        print("FAIL:", m)
    print(f"{totals['cases'] - len(failures)} identical, {len(failures)} failed; {totals['floats']} floats compared; "
          f"programs on the JIT {totals['jit']}, left to the interpreter {totals['interpreter']}; NaNs of another "
          f"sign or payload {totals['nan']}; cases drawn by the fused fragment stage {totals['fused']}")
    for why in sorted(totals["why"]):
        print("  on the interpreter:", why)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Execution tests: compile an HLSL shader, draw a full-screen quad on the VM, probe pixels.

The file format (tests/exec/*.shader_test) and the runner are in shader_test.py (shared with tests/exec7/run.py).
Every probe must pass.
"""
import argparse, os, pathlib, sys, tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import shader_test  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    a = ap.parse_args()
    hlslc = str(pathlib.Path(a.hlslc).resolve())
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="hlslc-exec-"))
    env = dict(os.environ, NO_COLOR="1")
    passed, failures = 0, []
    for f in sorted(HERE.glob("*.shader_test")):
        for blk in shader_test.shader_blocks(f):
            for prof in blk["profiles"]:
                n, fails, _ = shader_test.run_block(hlslc, blk, prof, tmp, env, f.stem)
                passed += n
                failures += [f"{f.name}#{blk['index']} [{prof}] {m}" for m in fails]
    for m in failures:
        print("FAIL:", m)
    print(f"{passed} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

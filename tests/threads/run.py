#!/usr/bin/env python3
"""Threads: every sample scene (samples/*.toml, samples/trade/*.toml) under every precision model, math mode and
0*inf rule renders the same bytes (float PFM) with --threads 2 and 3 as with --threads 1, and --stats gives the
same statistics (the tiles, and so the batches, do not depend on the thread count)."""
import argparse
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
OPTIONS = [[], ["--precision", "fp24"], ["--precision", "fp16"], ["--precision", "pp"], ["--precision", "ref"],
           ["--math", "d3d9"], ["--zero-times-inf", "zero"]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    a = ap.parse_args()
    scenes = sorted((ROOT / "samples").glob("*.toml")) + sorted((ROOT / "samples" / "trade").glob("*.toml"))
    failures = checks = 0
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            for opt in OPTIONS:
                outs = {}
                for t in (1, 2, 3):
                    out = pathlib.Path(tmp) / f"{scene.stem}_{t}.pfm"
                    p = subprocess.run([a.hlslc, "render", str(scene), *opt, "--threads", str(t), "--stats", "-o", str(out)],
                                       capture_output=True, text=True)
                    if p.returncode != 0:
                        print(f"FAIL {scene.name} {opt} --threads {t}: exit {p.returncode}: {p.stderr}")
                        failures += 1
                        break
                    outs[t] = (out.read_bytes(), [l for l in p.stdout.splitlines() if l.startswith("{")])
                if len(outs) != 3:
                    continue
                for t in (2, 3):
                    checks += 1
                    if outs[t][0] != outs[1][0]:
                        print(f"FAIL {scene.name} {' '.join(opt)}: --threads {t} image differs from --threads 1")
                        failures += 1
                    elif outs[t][1] != outs[1][1]:
                        print(f"FAIL {scene.name} {' '.join(opt)}: --threads {t} stats {outs[t][1]} != {outs[1][1]}")
                        failures += 1
    # a frame that fails (step limit) reports the same error for any thread count
    print(f"{checks - failures} passed, {failures} failed")
    return 1 if failures or checks == 0 else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Issue 7's execution probes: flow control, int/bool semantics, functions and relative addressing at every
profile level, for pixel and vertex shaders.

The format is tests/exec's (tests/exec/shader_test.py, which also runs the blocks), with vertex shader blocks:
`[vertex shader vs_1_1 vs_2_0 vs_3_0]` is drawn on the full-screen quad with a pass-through pixel shader, and
its TEXCOORD0 (or the `output` semantic) is probed. Expected values are written by hand in each file (Python
expressions of u, v; a comment gives the model where it is not obvious).

Expected failures: tests/exec7/xfail.txt lists the runs that fail with today's compiler, one a line,
`FILE#INDEX PROFILE  # reason` (INDEX counts the file's shader blocks from 1; no PROFILE = every profile of the
block). The suite passes when every run not listed passes; a listed run that now passes is reported as XPASS (the
line can be removed) without failing the suite. --write-xfail rewrites the file with the runs that fail now
(review each failure first: it must be a compiler limitation, not a test bug). --summary prints probe counts per
file and per profile.

  python3 tests/exec7/run.py --hlslc build/bin/hlslc [--summary] [--write-xfail] [-k FILTER] [-v] [-j 2]
"""
import argparse, collections, concurrent.futures, os, pathlib, sys, tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "exec"))
import shader_test  # noqa: E402

XFAIL = HERE / "xfail.txt"


def read_xfail():
    entries = {}
    if not XFAIL.exists():
        return entries
    for line in XFAIL.read_text().splitlines():
        body = line.split("  #")[0].strip()
        if not body or body.startswith("#"):
            continue
        parts = body.split()
        entries[(parts[0], parts[1] if len(parts) > 1 else "*")] = line
    return entries


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("--summary", action="store_true")
    ap.add_argument("--write-xfail", action="store_true")
    ap.add_argument("-k", default="", help="only blocks whose FILE#INDEX contains this")
    ap.add_argument("-v", action="store_true", help="print every failure, xfail ones included")
    ap.add_argument("-j", type=int, default=2)
    a = ap.parse_args()
    hlslc = str(pathlib.Path(a.hlslc).resolve())
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="hlslc-exec7-"))
    env = dict(os.environ, NO_COLOR="1")
    jobs = []
    for f in sorted(HERE.glob("*.shader_test")):
        for blk in shader_test.shader_blocks(f):
            key = f"{f.name}#{blk['index']}"
            if a.k and a.k not in key:
                continue
            for prof in blk["profiles"]:
                jobs.append((f, blk, prof, key))

    def run(job):
        f, blk, prof, key = job
        name = f"{f.stem}_{blk['index']}_{prof}"
        return shader_test.run_block(hlslc, blk, prof, tmp, env, name)

    with concurrent.futures.ThreadPoolExecutor(max(1, a.j)) as ex:
        results = list(ex.map(run, jobs))

    xfail = read_xfail()
    failures, xfails, xpasses, new_xfail = [], [], [], []
    per_file = collections.defaultdict(lambda: [0, 0, 0])  # passed probes, failed probes, blocks runs
    per_prof = collections.defaultdict(lambda: [0, 0, 0])
    passed = 0
    for (f, blk, prof, key), (n, fails, reason) in zip(jobs, results):
        total = shader_test.probe_count(blk)
        for d in (per_file[f.name], per_prof[prof]):
            d[0] += n
            d[1] += total - n
            d[2] += 1
        passed += n
        listed = (key, prof) in xfail or (key, "*") in xfail
        if fails:
            new_xfail.append(f"{key} {prof}  # {reason.strip()[:150]}")
            msgs = [f"{key} [{prof}] {m}" for m in fails]
            (xfails if listed else failures).extend(msgs)
        elif listed:
            xpasses.append(f"{key} {prof}")
    failing = len(new_xfail)
    if a.write_xfail:
        if a.k:  # keep the lines of the blocks that were not run
            ran = {(key, prof) for _, _, prof, key in jobs}
            new_xfail = [l for l in xfail.values() if tuple(l.split("  #")[0].split()[:2]) not in ran] + new_xfail
        XFAIL.write_text("# Runs of tests/exec7 that fail with today's compiler (tests/exec7/run.py --write-xfail).\n"
                         "# FILE#INDEX PROFILE  # the first error, or 'wrong value'. Remove a line when its run passes.\n"
                         + "".join(l + "\n" for l in new_xfail))
        print(f"wrote {XFAIL} ({len(new_xfail)} runs)")
    if a.v:
        for m in xfails:
            print("XFAIL:", m)
    for m in failures:
        print("FAIL:", m)
    for m in xpasses:
        print("XPASS (remove from xfail.txt):", m)
    if a.summary:
        print(f"{'file':28} {'runs':>5} {'passed':>7} {'failed':>7}")
        for k in sorted(per_file):
            p, q, r = per_file[k]
            print(f"{k:28} {r:5} {p:7} {q:7}")
        print(f"{'profile':28} {'runs':>5} {'passed':>7} {'failed':>7}")
        for k in sorted(per_prof):
            p, q, r = per_prof[k]
            print(f"{k:28} {r:5} {p:7} {q:7}")
    lines = sum(shader_test.probe_count(b) for f in sorted(HERE.glob("*.shader_test")) for b in shader_test.shader_blocks(f))
    unexpected = len({m.split(" [")[0] + m.split(" [")[1].split("]")[0] for m in failures})
    print(f"{lines} probes in the files (a fail block counts 1); {passed} probe runs passed; {len(jobs)} block runs: "
          f"{len(jobs) - failing} pass ({len(xpasses)} of them listed in xfail.txt), "
          f"{failing - unexpected} xfail, {unexpected} fail")
    if a.write_xfail:
        return 0
    print(f"{len(failures)} unexpected failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

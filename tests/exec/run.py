#!/usr/bin/env python3
"""Execution tests: compile an HLSL pixel shader, draw a full-screen quad on the VM, probe pixels.

File format (tests/exec/*.shader_test):
  [pixel shader ps_2_0]          HLSL source follows (entry point main); several profiles: [pixel shader ps_2_0 ps_3_0]
  [pixel shader fail X4532 ps_1_1]  the compile must fail with that code
  [test]                         lines: size WxH (default 4x4), const name=v0,v1,.. , texture name=checker|cube|...,
                                 probe X,Y = r, g, b, a [~ tol]
  Procedural textures are 64x64: checker has 8x8 cells, white (1,1,1,1) and (0.1,0.1,0.1,1), starting white.
Expected values are Python expressions, evaluated here (independently of hlslc) with math's names and
u = X / W, v = Y / H: the quad's texture coordinate at that pixel (D3D9 samples pixel centres at integers).
"""
import argparse, json, math, os, pathlib, subprocess, sys, tempfile

HERE = pathlib.Path(__file__).resolve().parent

def parse(path):
    blocks, cur = [], None
    for line in path.read_text().splitlines():
        s = line.strip()
        if s.startswith("[") and s.endswith("]"):
            words = s[1:-1].split()
            cur = {"kind": " ".join(words[:2]), "args": words[2:], "lines": []}
            blocks.append(cur)
        elif cur is not None:
            cur["lines"].append(line)
    return blocks

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    a = ap.parse_args()
    hlslc = str(pathlib.Path(a.hlslc).resolve())
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="hlslc-exec-"))
    env = dict(os.environ, NO_COLOR="1")
    passed, failures = 0, []
    for f in sorted(HERE.glob("*.shader_test")):
        shader, profiles, fail_code = None, [], None
        for b in parse(f):
            if b["kind"] == "pixel shader":
                shader = "\n".join(b["lines"])
                fail_code = None
                args = b["args"]
                if args and args[0] == "fail":
                    fail_code, args = args[1], args[2:]
                profiles = args or ["ps_2_0"]
                src = tmp / (f.stem + ".hlsl")
                src.write_text(shader)
                if fail_code:
                    for prof in profiles:
                        p = subprocess.run([hlslc, "/T", prof, "/E", "main", str(src)], capture_output=True, text=True, env=env)
                        if p.returncode != 0 and f"error {fail_code}" in p.stderr:
                            passed += 1
                        else:
                            failures.append(f"{f.name} [{prof}]: expected {fail_code}, got rc={p.returncode}\n{p.stderr}")
                continue
            if b["kind"] != "test" or shader is None:
                continue
            w, h, consts, probes, textures = 4, 4, [], [], []
            for line in b["lines"]:
                s = line.strip()
                if not s or s.startswith("#"):
                    continue
                if s.startswith("size"):
                    w, h = map(int, s.split()[1].split("x"))
                elif s.startswith("const"):
                    consts.append(s.split(None, 1)[1].replace(" ", ""))
                elif s.startswith("texture"):
                    textures.append(s.split(None, 1)[1].replace(" ", ""))
                elif s.startswith("probe"):
                    xy, rest = s[5:].split("=", 1)
                    x, y = map(int, xy.split(","))
                    tol = 1e-5
                    if "~" in rest:
                        rest, t = rest.split("~")
                        tol = float(t)
                    probes.append((x, y, rest, tol, s))
            for prof in profiles:
                cmd = [hlslc, "render", "--ps", f"{src}:main", "-T", prof, "--quad", "--size", f"{w}x{h}"]
                for c in consts:
                    cmd += ["--const", c]
                for t in textures:
                    cmd += ["--texture", t]
                for x, y, _, _, _ in probes:
                    cmd += ["--probe", f"{x},{y}"]
                p = subprocess.run(cmd, capture_output=True, text=True, env=env)
                if p.returncode != 0:
                    failures.append(f"{f.name} [{prof}]: render failed\n{p.stderr}")
                    continue
                got = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{\"x\"")]
                for (x, y, expr, tol, text), g in zip(probes, got):
                    scope = {k: getattr(math, k) for k in dir(math) if not k.startswith("_")}
                    scope.update(u=x / w, v=y / h, saturate=lambda t: min(1.0, max(0.0, t)))
                    want = [float(e) for e in eval("(" + expr + ",)", scope)]
                    ok = len(want) == 4 and all(
                        (math.isnan(wv) and math.isnan(gv)) or abs(gv - wv) <= tol * max(1.0, abs(wv))
                        for wv, gv in zip(want, g["rgba"]))
                    if ok:
                        passed += 1
                    else:
                        failures.append(f"{f.name} [{prof}] {text}: got {g['rgba']}, want {want}")
    for m in failures:
        print("FAIL:", m)
    print(f"{passed} passed, {len(failures)} failed")
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())

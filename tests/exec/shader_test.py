"""The .shader_test format and its runner, shared by tests/exec/run.py and tests/exec7/run.py.

File format (*.shader_test):
  [pixel shader ps_2_0]             HLSL source follows (entry point main); several profiles: [pixel shader ps_2_0 ps_3_0]
  [pixel shader fail X4532 ps_1_1]  the compile must fail with that code, with a location: `file(line,col): error X4532`
  [vertex shader vs_1_1 vs_3_0]     a vertex shader (entry main, it must write POSITION), drawn on the full-screen quad
                                    with a pass-through pixel shader (ps_2_0, ps_3_0 for vs_3_0) that returns the
                                    interpolated TEXCOORD0 (or the semantic named by `output` in [test])
  [vertex shader fail X3511 vs_1_1] the same for a vertex shader that must not compile
  [test]                            lines: size WxH (default 4x4), const name=v0,v1,.. , texture name=checker|cube|...,
                                    precision fp32|fp24|fp16|pp|ref, output TEXCOORD0|COLOR0 (vertex shaders),
                                    probe X,Y = r, g, b, a [~ tol]
  Procedural textures are 64x64: checker has 8x8 cells, white (1,1,1,1) and (0.1,0.1,0.1,1), starting white.
  `const` takes the values of a whole parameter: an array's elements one after the other (float4 K[3]: 12 values),
  ints and bools as numbers (the scene uploads them to c#, i# or b#, wherever the constant table puts them); a
  register name (c4, i0, b1) binds 4 values a register.

Expected values are Python expressions, evaluated here (independently of hlslc) with math's names and
u = X / W, v = Y / H: the quad's texture coordinate at that pixel (D3D9 samples pixel centres at integers).
Helpers: saturate(t); f16(t), the IEEE binary16 rounding of t (for `precision pp` probes of half code);
trunc(t) (toward zero); corner(f): the value a vertex shader output f(s, t) computed at the quad's four corners
(s, t in {0, 1}: the corner's texture coordinate) takes at this pixel after interpolation over the quad's two
triangles (corners (0,1), (1,0), (0,0) and (0,1), (1,1), (1,0); the diagonal is s + t = 1).
"""
import json, math, pathlib, re, struct, subprocess

PASS_PS = "float4 main(float4 t : {sem}) : COLOR {{ return t; }}\n"


def parse(path):
    """Blocks of a .shader_test file: kind ('pixel shader', 'vertex shader', 'test'), args, lines, line number."""
    blocks, cur = [], None
    for n, line in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        s = line.strip()
        words = s[1:-1].split() if s.startswith("[") and s.endswith("]") else []
        if words and (words[0] == "test" or words[:2] in (["pixel", "shader"], ["vertex", "shader"])):
            cur = {"kind": " ".join(words[:2]), "args": words[2:], "lines": [], "line": n}
            blocks.append(cur)
        elif cur is not None:
            cur["lines"].append(line)
    return blocks


def shader_blocks(path):
    """The shader blocks of a file, numbered from 1, each with its [test] blocks:
    [{index, stage, source, profiles, fail_code, tests: [test dicts], line}]."""
    out = []
    for b in parse(path):
        if b["kind"] in ("pixel shader", "vertex shader"):
            args, fail_code = b["args"], None
            if args and args[0] == "fail":
                fail_code, args = args[1], args[2:]
            stage = "ps" if b["kind"] == "pixel shader" else "vs"
            out.append({"index": len(out) + 1, "stage": stage, "source": "\n".join(b["lines"]) + "\n",
                        "profiles": args or (["ps_2_0"] if stage == "ps" else ["vs_2_0"]), "fail_code": fail_code,
                        "tests": [], "line": b["line"]})
        elif b["kind"] == "test" and out:
            out[-1]["tests"].append(parse_test(b["lines"]))
    return out


def parse_test(lines):
    t = {"size": (4, 4), "consts": [], "textures": [], "probes": [], "precision": None, "output": "TEXCOORD0"}
    for line in lines:
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith("size"):
            t["size"] = tuple(map(int, s.split()[1].split("x")))
        elif s.startswith("const"):
            t["consts"].append(s.split(None, 1)[1].replace(" ", ""))
        elif s.startswith("texture"):
            t["textures"].append(s.split(None, 1)[1].replace(" ", ""))
        elif s.startswith("precision"):
            t["precision"] = s.split()[1]
        elif s.startswith("output"):
            t["output"] = s.split()[1]
        elif s.startswith("probe"):
            xy, rest = s[5:].split("=", 1)
            x, y = map(int, xy.split(","))
            tol = 1e-5
            if "~" in rest:
                rest, tt = rest.split("~")
                tol = float(tt)
            t["probes"].append((x, y, rest, tol, s))
        else:
            raise ValueError(f"unknown [test] line: {s}")
    return t


def f16(x):
    return struct.unpack("<e", struct.pack("<e", x))[0]


def corner(f, u, v):
    """Interpolation of per-corner values f(s, t) over the quad's two triangles, at texture coordinate (u, v)."""
    if u + v <= 1:  # corners (0,0), (1,0), (0,1)
        a, b, c = f(0, 0), f(1, 0), f(0, 1)
        return a + u * (b - a) + v * (c - a)
    a, b, c = f(1, 1), f(0, 1), f(1, 0)  # corners (1,1), (0,1), (1,0)
    return a + (1 - u) * (b - a) + (1 - v) * (c - a)


def expected(expr, x, y, w, h):
    scope = {k: getattr(math, k) for k in dir(math) if not k.startswith("_")}
    u, v = x / w, y / h
    scope.update(u=u, v=v, saturate=lambda t: min(1.0, max(0.0, t)), f16=f16, trunc=math.trunc,
                 corner=lambda f: corner(f, u, v))
    return [float(e) for e in eval("(" + expr + ",)", scope)]


ERROR_AT = re.compile(r"\(\d+,\d+(?:-\d+)?\): error (X\d{4})")


def run_block(hlslc, blk, prof, tmp, env, name):
    """Compiles (and renders) one shader block at one profile. Returns (passed probe count, [failure messages],
    reason): reason is a short text for the first failure (the compiler's first error line, or 'wrong value')."""
    src = tmp / f"{name}.hlsl"
    src.write_text(blk["source"])
    if blk["fail_code"]:
        p = subprocess.run([hlslc, "/T", prof, "/E", "main", str(src)], capture_output=True, text=True, env=env)
        codes = [m.group(1) for m in ERROR_AT.finditer(p.stderr)]
        if p.returncode != 0 and blk["fail_code"] in codes:
            return 1, [], ""
        first = p.stderr.strip().splitlines()[0] if p.stderr.strip() else f"rc={p.returncode}, no error"
        first = re.sub(r"\S*/(\w+\.hlsl)", r"\1", first)
        return 0, [f"expected {blk['fail_code']} with a location, got rc={p.returncode}\n{p.stderr}"], first
    passed, fails, reason = 0, [], ""
    for t in blk["tests"]:
        w, h = t["size"]
        if blk["stage"] == "ps":
            cmd = [hlslc, "render", "--ps", f"{src}:main", "-T", prof]
        else:
            psrc = tmp / f"{name}.ps.hlsl"
            psrc.write_text(PASS_PS.format(sem=t["output"]))
            cmd = [hlslc, "render", "--vs", f"{src}:main", "--vs-profile", prof, "--ps", f"{psrc}:main",
                   "-T", "ps_3_0" if prof.startswith("vs_3") else "ps_2_0"]
        cmd += ["--quad", "--size", f"{w}x{h}"]
        if t["precision"]:
            cmd += ["--precision", t["precision"]]
        for c in t["consts"]:
            cmd += ["--const", c]
        for tx in t["textures"]:
            cmd += ["--texture", tx]
        for x, y, _, _, _ in t["probes"]:
            cmd += ["--probe", f"{x},{y}"]
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if p.returncode != 0:
            fails.append(f"render failed\n{p.stderr}")
            errs = [l for l in p.stderr.splitlines() if "error" in l]
            reason = reason or (errs[0] if errs else p.stderr.strip().splitlines()[0] if p.stderr.strip() else "render failed")
            continue
        got = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{\"x\"")]
        for (x, y, expr, tol, text), g in zip(t["probes"], got):
            want = expected(expr, x, y, w, h)
            rgba = [float(c) for c in g["rgba"]]  # "nan", "inf", "-inf" read as floats
            ok = len(want) == 4 and all(
                (math.isnan(wv) and math.isnan(gv)) or abs(gv - wv) <= tol * max(1.0, abs(wv))
                for wv, gv in zip(want, rgba))
            if ok:
                passed += 1
            else:
                fails.append(f"{text}: got {g['rgba']}, want {want}")
                reason = reason or "wrong value"
    return passed, fails, re.sub(r"\S*/(\w+\.hlsl)", r"\1", reason)


def probe_count(blk):
    return 1 if blk["fail_code"] else sum(len(t["probes"]) for t in blk["tests"])

#!/usr/bin/env python3
"""Scene and render command-line tests (the defects of issue 9): every case writes its own scene files and
shaders to a temporary folder, runs `hlslc render` there and checks the exit code, the message (key and line),
the probed pixels and that no output file appeared on failure.

  run.py --hlslc build/bin/hlslc [-v]
"""
import argparse, json, math, os, pathlib, shutil, struct, subprocess, sys, tempfile, zlib

def png_bytes(w, h, rgb):
    raw = b"".join(b"\x00" + bytes(rgb) * w for _ in range(h))
    chunk = lambda k, d: struct.pack(">I", len(d)) + k + d + struct.pack(">I", zlib.crc32(k + d) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))

def strict_json(line):
    def bad(c):
        raise ValueError(f"not JSON: {c}")
    return json.loads(line, parse_constant=bad)

# Shaders and effects, written for these tests.
QUAD_VS_FX = """
float4 VS(float4 p : POSITION, float2 t : TEXCOORD0, out float2 o : TEXCOORD0) : POSITION { o = t; return p; }
"""
ATTEN_FX = """
float3 Atten = {0.25, 0.5, 0.75};
float4 Tint = float4(1, 0, 0, 1);
float Scale = -0.5;
float3 LightPos[4];
float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return float4(Atten * Tint.x + LightPos[1] + LightPos[3], Scale); }
technique T { pass P0 { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
"""
TOON_FX = """
texture Ramp;
sampler RampS = sampler_state { Texture = <Ramp>; MinFilter = Point; MagFilter = Point; };
""" + QUAD_VS_FX + """
float4 PS(float2 t : TEXCOORD0) : COLOR { return tex2D(RampS, t); }
technique T { pass P0 { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
"""
CONST_PS = "float4 a;\nfloat4 main() : COLOR { return a; }\n"
UV_PS = "float4 main(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 0, 1); }\n"
# texldl with c0.w as the LOD, and texld of uv * c0.x (LOD from the derivatives); no constant table: c0 and s0
# bind by register
LOD_ASM = ("ps_3_0\ndcl_texcoord v0.xy\ndcl_2d s0\nmov r1, v0\nmov r1.w, c0.w\ntexldl r0, r1, s0\nmul r2, v0, c0.x\n"
           "texld r3, r2, s0\nadd oC0, r0, r3\n")
VPOS_PS = "float4 main(float2 pos : VPOS, float2 uv : TEXCOORD0) : COLOR { return float4(pos, uv); }\n"
VPOS_ASM = "ps_3_0\ndcl vPos.xy\ndcl vFace\nmov r0.xy, vPos\nmov r0.z, vFace\nmov r0.w, c0.x\nmov oC0, r0\n"
NOCTAB_ASM = "ps_2_0\ndcl t0.xy\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n"
LOOP_ASM = "ps_3_0\ndefi i0, 255, 0, 0, 0\ndef c0, 0.001, 0, 0, 1\nmov r0, c0.y\nrep i0\nadd r0, r0, c0.x\nendrep\nmov oC0, r0\n"
LOOP3_ASM = ("ps_3_0\ndefi i0, 255, 0, 0, 0\ndef c0, 1, 0, 0, 1\nmov r0, c0.y\nrep i0\nrep i0\nrep i0\nadd r0, r0, c0.x\n"
             "endrep\nendrep\nendrep\nmov oC0, r0\n")
MY_VS = ("float4 main(float4 p : POSITION, float2 t : TEXCOORD0, out float2 o : TEXCOORD0) : POSITION\n"
         "{ o = float2(0.25, 0.75); return p; }\n")
MRT_PS = ("struct O { float4 c0 : COLOR0; float4 c1 : COLOR1; };\n"
          "O main(float2 uv : TEXCOORD0) { O o; o.c0 = float4(uv, 0, 1); o.c1 = float4(1, 0, 0, 1); return o; }\n")
SPHERE_FX = """
float4x4 wvp : WORLDVIEWPROJECTION;
float4 vec;
float4 VS(float4 p : POSITION) : POSITION { return mul(p, wvp); }
float4 PS() : COLOR { return vec; }
technique T { pass P0 { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
"""

class Runner:
    def __init__(self, hlslc, verbose):
        self.hlslc, self.verbose = hlslc, verbose
        self.passed, self.failures = 0, []
        self.root = pathlib.Path(tempfile.mkdtemp(prefix="hlslc-scene-"))
        self.env = dict(os.environ, NO_COLOR="1")

    def case(self, name):
        d = self.root / name.replace(" ", "_").replace("/", "_")[:60]
        d.mkdir(parents=True, exist_ok=True)
        return d

    def run(self, d, args, timeout=120):
        p = subprocess.run([self.hlslc] + args, cwd=d, capture_output=True, text=True, env=self.env, timeout=timeout)
        if self.verbose:
            print("$ hlslc " + " ".join(args) + f"\n  rc={p.returncode}\n  {p.stdout.strip()}\n  {p.stderr.strip()}")
        return p

    def check(self, name, ok, detail=""):
        if ok:
            self.passed += 1
        else:
            self.failures.append(f"{name}: {detail}")

    def asm(self, d, name, text):
        (d / (name + ".asm")).write_text(text)
        p = self.run(d, ["asm", name + ".asm", "-o", name + ".bin"])
        assert p.returncode == 0, p.stderr
        return name + ".bin"

    def probes(self, p):
        out = []
        for line in p.stdout.splitlines():
            j = strict_json(line)
            if "rgba" in j:
                out.append(j["rgba"])
        return out

    def expect_ok(self, name, d, args, probes=None, tol=1e-5, stderr_has=()):
        p = self.run(d, args)
        if p.returncode != 0:
            self.check(name, False, f"rc={p.returncode}\n{p.stderr}")
            return p
        try:
            got = self.probes(p)
        except ValueError as e:
            self.check(name, False, f"{e}: {p.stdout}")
            return p
        if probes is not None:
            ok = len(got) == len(probes) and all(
                (isinstance(w, str) and g == w) or (not isinstance(w, str) and not isinstance(g, str) and abs(g - w) <= tol)
                for gv, wv in zip(got, probes) for g, w in zip(gv, wv))
            self.check(name, ok, f"probes {got}, expected {probes}\n{p.stderr}")
        for s in stderr_has:
            self.check(name + f" (stderr has {s!r})", s in p.stderr, p.stderr)
        return p

    def expect_error(self, name, d, args, has, out=None, rc=1):
        """The command fails with exit code `rc`, stderr contains every string of `has`, and `out` (when
        given) was not written, nor any temporary next to it."""
        before = set(d.iterdir())
        p = self.run(d, args)
        ok = p.returncode == rc and all(h in p.stderr for h in has)
        self.check(name, ok, f"rc={p.returncode} (want {rc}), stderr:\n{p.stderr}\nwant: {has}")
        if out is not None:
            self.check(name + " (no output)", not (d / out).is_file(), f"{out} was written")
        after = set(d.iterdir())
        leftovers = [x.name for x in after - before if "hlslc-tmp" in x.name]
        self.check(name + " (no temporaries)", not leftovers, f"left {leftovers}")
        return p

def scene_errors(r):
    """Item 10: every malformed key is an error naming the key and its line."""
    base = 'effect = "s.fx"\n'
    cases = [
        ("size string", base + 'size = "big"\n', 2, ["'size' must be two positive integers [W, H]"]),
        ("size one value", base + "size = [64]\n", 2, ["'size' must be two positive integers"]),
        ("size zero", base + "size = [0, 64]\n", 2, ["'size' must be two positive integers"]),
        ("size float", base + "size = [64.5, 64]\n", 2, ["'size'"]),
        ("clear string", base + 'clear = "black"\n', 2, ["'clear' must be 4 numbers [r, g, b, a]"]),
        ("clear three", base + "clear = [0, 0, 0]\n", 2, ["'clear' must be 4 numbers"]),
        ("cull", base + 'cull = "sideways"\n', 2, ["'cull' must be one of \"ccw\", \"cw\", \"none\" (got \"sideways\")"]),
        ("technique number", base + "technique = 7\n", 2, ["'technique' must be a string"]),
        ("effect number", "effect = 3\n", 1, ["'effect' must be a string"]),
        ("quad string", base + 'quad = "yes"\n', 2, ["'quad' must be true or false"]),
        ("unknown top key", base + "sise = [4, 4]\n", 2, ["unknown key 'sise'"]),
        ("eye two", base + "[camera]\neye = [0, 0]\n", 3, ["'eye' must be 3 numbers [x, y, z]"]),
        ("eye strings", base + '[camera]\ntarget = [0, "a", 0]\n', 3, ["'target' must be 3 numbers"]),
        ("fov", base + "[camera]\nfov = 0\n", 3, ["'fov' must be a positive number"]),
        ("fov 180", base + "[camera]\nfov = 180\n", 3, ["'fov' must be between 0 and 180"]),
        ("camera key", base + "[camera]\nfov = 40\nnaer = 1\n", 4, ["unknown key 'naer' in [camera]"]),
        ("radius string", base + '[mesh]\ntype = "sphere"\nradius = "one"\n', 4, ["'radius' must be a positive number"]),
        ("radius negative", base + "[mesh]\nradius = -1\n", 3, ["'radius' must be a positive number"]),
        ("segment misspelt", base + "[mesh]\nsegment = [10, 10]\n", 3,
         ["unknown key 'segment' in [mesh] (known: type, segments, radius, size, minor_radius, file)"]),
        ("segments too few", base + "[mesh]\nsegments = [2, 10]\n", 3, ["'segments' must be two integers"]),
        ("mesh type", base + '[mesh]\ntype = "teapot"\n', 3, ["'type' must be one of \"quad\", \"sphere\"", "(got \"teapot\")"]),
        ("obj without file", base + '[mesh]\ntype = "obj"\n', 2, ["mesh type \"obj\" needs 'file'"]),
        ("mesh not a table", base + 'mesh = "sphere"\n', 2, ["'mesh' must be a table"]),
        ("texture key", base + "[textures.ColorMap]\nprocedural = \"checker\"\ncolour_a = [1, 0, 0, 1]\n", 4,
         ["unknown key 'colour_a' in [textures.ColorMap]"]),
        ("min_filter", base + '[textures.ColorMap]\nmin_filter = "anisotropic"\n', 3,
         ["'min_filter' must be one of \"point\", \"linear\" (got \"anisotropic\")"]),
        ("address", base + '[textures.ColorMap]\naddress_u = "border"\n', 3, ["'address_u' must be one of \"wrap\", \"clamp\", \"mirror\""]),
        ("procedural", base + '[textures.ColorMap]\nprocedural = "marble"\n', 3, ["'procedural' must be one of"]),
        ("texture size", base + "[textures.ColorMap]\nsize = [8192, 8192]\n", 3, ["'size' must be two integers [W, H] from 1 to 4096"]),
        ("color count", base + "[textures.ColorMap]\ncolor_b = [1, 0]\n", 3, ["'color_b' must be 4 numbers"]),
        ("texture file and procedural", base + '[textures.ColorMap]\nfile = "x.png"\nprocedural = "cube"\n', 2,
         ["has both 'file' and 'procedural'"]),
        ("precision", base + 'precision = "fp8"\n', 2,
         ["'precision' must be one of \"fp32\", \"fp24\", \"fp16\", \"pp\", \"ref\" (got \"fp8\")"]),
        ("precision number", base + "precision = 24\n", 2, ["'precision' must be one of \"fp32\""]),
        ("math", base + 'math = "fast"\n', 2, ["'math' must be one of \"exact\", \"d3d9\" (got \"fast\")"]),
        ("param string array", base + '[params]\nvec = [1, "x", 0, 0]\n', 3, ["parameter 'vec': values must be numbers"]),
        ("param table", base + "[params]\nvec = { x = 1 }\n", 3, ["parameter 'vec' must be a number, an array"]),
        ("vs key", '[ps]\nfile = "p.hlsl"\nentyr = "main"\n', 3, ["unknown key 'entyr' in [ps]"]),
        ("image too large", base + "size = [8192, 8192]\n", 2, ["over the limit of 16777216 pixels"]),
        ("image side", base + "size = [9000, 16]\n", 2, ["each at most 8192"]),
        ("mesh too large", base + "[mesh]\nsegments = [100000, 100000]\n", 3,
         ["'segments' [100000, 100000] makes 10000200001 vertices, over the limit of 1000000"]),
        ("TOML syntax", base + "size = [4, 4\n", None, ["s.toml(2,14): error: "]),
        # toml++ 3.3.0 has undefined behaviour on some non-ASCII code points where it expects whitespace
        # (marzer/tomlplusplus#295); outside strings and comments they are rejected first
        ("U+03EF outside strings", base + "size = [4, 4]\n\u03ef\n", 3, ["U+03EF is a character the TOML library"]),
        ("U+FDBF after a backslash", base + 'technique = """\\\ufdbf"""\n', 2, ["U+FDBF is a character"]),
        ("U+00E9 after a line-ending backslash", base + 'technique = """\\\n  \u00e9"""\n', 3,
         ["U+00E9 is a character", "write it as \\u00E9"]),
        ("U+FDBF after a number", base + 'size = [-0."\ufdbf]\n', 2, ["U+FDBF is a character"]),
        ("neither effect nor ps", "size = [4, 4]\n", None, ["the scene names neither an effect nor a pixel shader"]),
    ]
    for name, text, line, has in cases:
        d = r.case("err " + name)
        (d / "s.toml").write_text(text)
        (d / "s.fx").write_text(SPHERE_FX)
        want = list(has) + ([f"s.toml({line}): error: "] if line else ["error: "])
        r.expect_error("scene error: " + name, d, ["render", "s.toml", "-o", "out.png"], want, out="out.png")

DIV_PS = "float4 c;\nfloat4 main() : COLOR { return c.x / c.y; }\n"
DIV_PP_ASM = "ps_2_0\nrcp_pp r0, c0.y\nrcp r1, c0.y\nmov r0.y, r1.x\nmov oC0, r0\n"

def precision_cases(r):
    """Issue 10: the precision models and math modes through the compiler and the VM; the expected values are
    1/3 rounded to 24, 17 and 11 significant bits (worked out with exact fractions)."""
    # probes print the shortest decimal that reads back as the float: within 1.5e-8 (half an ulp at 1/3) of it,
    # while the neighbouring floats are 3e-8 away
    tol = 1.5e-8
    third = {"fp32": 0.3333333432674408, "fp24": 0.333332061767578125, "fp16": 0.333251953125,
             "pp": 0.3333333432674408, "ref": 0.3333333432674408}
    d = r.case("precision")
    (d / "p.hlsl").write_text(DIV_PS)
    quad = ["render", "--ps", "p.hlsl", "--quad", "--size", "2x2", "--const", "c=1,3,0,0", "--probe", "0,0"]
    for model, v in third.items():
        r.expect_ok(f"--precision {model}: 1/3", d, quad + ["--precision", model], [[v, v, v, v]], tol=tol)
    pp = r.asm(d, "pp", DIV_PP_ASM)
    r.expect_ok("--precision pp: rcp_pp at s10e5, rcp at fp32", d,
                ["render", "--ps", pp, "--quad", "--size", "2x2", "--const", "c0=1,3,0,0", "--probe", "0,0", "--precision", "pp"],
                [[0.333251953125, 0.3333333432674408, 0.333251953125, 0.333251953125]], tol=tol)
    # scene keys, and the flags override them
    (d / "s.toml").write_text('precision = "fp16"\nmath = "d3d9"\nquad = true\nsize = [2, 2]\n[ps]\nfile = "p.hlsl"\n'
                              '[params]\nc = [1, 3, 0, 0]\n')
    r.expect_ok("scene precision = \"fp16\"", d, ["render", "s.toml", "--probe", "0,0"], [[0.333251953125] * 4], tol=tol)
    r.expect_ok("--precision overrides the scene's", d, ["render", "s.toml", "--probe", "0,0", "--precision", "fp24"],
                [[0.333332061767578125] * 4], tol=tol)
    # math d3d9: rcp(3) cut to 21 fraction bits toward zero; 1/3 = 1.0101...b * 2^-2, so in steps of 2^-23
    d3d9 = (2 ** 23 // 3) / 2.0 ** 23
    r.expect_ok("--math d3d9: rcp at 21 bits", d, quad + ["--math", "d3d9"], [[d3d9] * 4], tol=tol)
    r.expect_ok("--math exact", d, quad + ["--math", "exact"], [[third["fp32"]] * 4], tol=tol)
    (d / "m.toml").write_text('math = "d3d9"\nquad = true\nsize = [2, 2]\n[ps]\nfile = "p.hlsl"\n[params]\nc = [1, 3, 0, 0]\n')
    r.expect_ok("scene math = \"d3d9\"", d, ["render", "m.toml", "--probe", "0,0"], [[d3d9] * 4], tol=tol)
    r.expect_ok("--math exact overrides the scene's", d, ["render", "m.toml", "--probe", "0,0", "--math", "exact"],
                [[third["fp32"]] * 4], tol=tol)
    # 0 * inf
    (d / "z.hlsl").write_text("float4 c;\nfloat4 main() : COLOR { return c.x * c.y; }\n")
    zq = ["render", "--ps", "z.hlsl", "--quad", "--size", "2x2", "--const", "c=0,inf,0,0", "--probe", "0,0"]
    r.expect_ok("0 * inf is NaN by default", d, zq, [["nan"] * 4])
    r.expect_ok("--zero-times-inf zero", d, zq + ["--zero-times-inf", "zero"], [[0, 0, 0, 0]])
    # --stats "modeled"
    p = r.run(d, ["render", "--ps", "p.hlsl", "--quad", "--size", "2x2", "--const", "c=1,3,0,0", "--stats", "--precision", "fp24"])
    try:
        j = strict_json(p.stdout.splitlines()[0])
        m = j["modeled"]
        ok = (m[0] == "precision fp24 (pixel shader), fp32 (vertex shader)" and "math exact" in m and
              "depth test (less)" in m and not any("texture" in x or "derivatives" in x for x in m) and j["pixels"] == 4 and
              list(j)[:6] == ["vertices", "triangles", "culled", "pixels", "quads", "instructions"])
    except (ValueError, IndexError, KeyError) as e:
        ok, m = False, str(e)
    r.check("--stats modeled: the precision, no texture filtering or derivatives", ok, f"{p.stdout} {p.stderr}")
    (d / "t.hlsl").write_text("sampler2D s;\nfloat4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(s, uv); }\n")
    p = r.run(d, ["render", "--ps", "t.hlsl", "--quad", "--size", "2x2", "--texture", "s=checker", "--stats", "--precision", "ref"])
    try:
        m = strict_json(p.stdout.splitlines()[0])["modeled"]
        ok = m[0] == "precision ref (pixel shader), ref (vertex shader)" and "texture filtering" in m and "derivatives (2x2 quads)" in m
    except (ValueError, IndexError, KeyError) as e:
        ok, m = False, str(e)
    r.check("--stats modeled: texture filtering and derivatives when sampled", ok, f"{p.stdout} {p.stderr}")
    # the flags' diagnostics
    r.expect_error("--precision fp8", d, quad + ["--precision", "fp8", "-o", "o.png"],
                   ["--precision takes fp32, fp24, fp16, pp or ref, not 'fp8'"], out="o.png", rc=2)
    r.expect_error("--math fast", d, quad + ["--math", "fast", "-o", "o.png"], ["--math takes exact or d3d9, not 'fast'"],
                   out="o.png", rc=2)
    r.expect_error("--zero-times-inf one", d, quad + ["--zero-times-inf", "one", "-o", "o.png"],
                   ["--zero-times-inf takes nan or zero, not 'one'"], out="o.png", rc=2)
    r.expect_error("--precision without a value", d, ["render", "--ps", "p.hlsl", "--quad", "--precision"],
                   ["'--precision' needs a value"], rc=2)

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args()
    r = Runner(str(pathlib.Path(a.hlslc).resolve()), a.verbose)

    # 1. limits and the per-invocation step limit
    d = r.case("limits")
    (d / "p.hlsl").write_text(UV_PS)
    r.expect_error("--size over the side limit", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "9000x16", "-o", "o.png"],
                   ["error: image size 9000x16: each side must be from 1 to 8192"], out="o.png")
    r.expect_error("--size over the pixel limit", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "8192x8192", "-o", "o.png"],
                   ["over the limit of 16777216 pixels"], out="o.png")
    r.expect_error("--size malformed", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "64", "-o", "o.png"],
                   ["--size takes WxH"], out="o.png", rc=2)
    loop = r.asm(d, "loop", LOOP_ASM)
    p = r.expect_ok("a frame over 4M instructions in total renders (the limit is per pixel)", d,
                    ["render", "--ps", loop, "--quad", "--size", "800x800", "--probe", "5,5", "--stats"], [[0.255, 0.255, 0.255, 0.255]], tol=1e-4)
    try:
        st = [strict_json(l) for l in p.stdout.splitlines() if "instructions" in l][0]
        r.check("stats: more than 4M instructions executed", st["instructions"] > 1 << 22, str(st))
    except (IndexError, ValueError) as e:
        r.check("stats: more than 4M instructions executed", False, f"{e}: {p.stdout}")
    loop3 = r.asm(d, "loop3", LOOP3_ASM)
    r.expect_error("one pixel over the step limit", d, ["render", "--ps", loop3, "--quad", "--size", "2x2", "-o", "o.png"],
                   ["error: pixel shader exceeded the step limit (4194304 instructions per pixel)"], out="o.png")
    (d / "sphere.fx").write_text(SPHERE_FX)
    (d / "big.toml").write_text('effect = "sphere.fx"\n[mesh]\ntype = "torus"\nsegments = [2000, 1000]\n[params]\nvec = [1, 1, 1, 1]\n')
    r.expect_error("torus over the vertex limit", d, ["render", "big.toml", "-o", "o.png"],
                   ["big.toml(4): error: 'segments' [2000, 1000] makes 2003001 vertices, over the limit of 1000000"], out="o.png")
    (d / "ok.toml").write_text('effect = "sphere.fx"\nsize = [32, 32]\n[mesh]\nsegments = [900, 1000]\n[params]\nvec = [1, 0.5, 0, 1]\n')
    r.expect_ok("a sphere just under the vertex limit", d, ["render", "ok.toml", "--probe", "16,16"], [[1, 0.5, 0, 1]])

    # 2. NaN / inf / huge LODs on a mipmapped texture with a linear mip filter
    d = r.case("lod")
    lod = r.asm(d, "lod", LOD_ASM)
    for kname, k in [("nan lod", "[1, 0, 0, nan]"), ("inf lod", "[1, 0, 0, inf]"), ("-inf lod", "[1, 0, 0, -inf]"),
                     ("huge scale", "[5e18, 0, 0, 0]"), ("huge lod", "[1, 0, 0, 1e30]"), ("nan scale", "[nan, 0, 0, 0]")]:
        (d / "s.toml").write_text(f'size = [8, 8]\n[ps]\nfile = "{lod}"\n[params]\nc0 = {k}\n'
                                  '[textures.s0]\nprocedural = "checker"\nsize = [64, 64]\nmip_filter = "linear"\n'
                                  'min_filter = "linear"\n')
        p = r.expect_ok("texture LOD: " + kname, d, ["render", "s.toml", "--probe", "3,3", "--probe", "0,0"])
        try:
            vals = [x for v in r.probes(p) for x in v]
            r.check("texture LOD gives finite colours: " + kname, len(vals) == 8 and all(isinstance(x, (int, float)) for x in vals), str(vals))
        except ValueError as e:
            r.check("texture LOD gives finite colours: " + kname, False, str(e))

    # 3. --probe prints valid JSON for NaN and infinities
    d = r.case("probe json")
    (d / "p.hlsl").write_text(CONST_PS)
    r.expect_ok("probe: NaN and inf as strings", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "2x2", "--const", "a=nan,inf,-inf,0.5",
                                                    "--probe", "1,1"], [["nan", "inf", "-inf", 0.5]])

    # 4. --quad with a ps_3_0 shader that declares VPOS
    d = r.case("vpos")
    (d / "p.hlsl").write_text(VPOS_PS)
    p = r.run(d, ["render", "--ps", "p.hlsl", "-T", "ps_3_0", "--quad", "--size", "4x4", "--probe", "2,1"])
    r.check("VPOS in HLSL: no duplicate-semantic error from the quad's vertex shader",
            p.returncode == 0 and "X4502" not in p.stderr and "used more than once" not in p.stderr, p.stderr)
    # VPOS is vPos: the pixel's integer position (2, 1), then the texture coordinate (2/4, 1/4)
    r.expect_ok("VPOS in HLSL reads vPos", d,
                ["render", "--ps", "p.hlsl", "-T", "ps_3_0", "--quad", "--size", "4x4", "--probe", "2,1"], [[2, 1, 0.5, 0.25]])
    vpos = r.asm(d, "vpos", VPOS_ASM)
    r.expect_ok("vPos and vFace in ps_3_0 bytecode", d, ["render", "--ps", vpos, "--quad", "--size", "4x4", "--const", "c0=1,0,0,0",
                                                        "--probe", "3,2", "--probe", "0,0"], [[3, 2, 1, 1], [0, 0, 1, 1]])

    # 5. binding by register satisfies the constant-table parameter in that register
    d = r.case("register binding")
    (d / "p.hlsl").write_text(CONST_PS)
    p = r.run(d, ["/T", "ps_2_0", "/E", "main", "p.hlsl", "/Fo", "p.bin"])
    assert p.returncode == 0, p.stderr
    r.expect_ok("--const c0=... binds parameter a (bytecode)", d, ["render", "--ps", "p.bin", "--quad", "--size", "2x2", "--const", "c0=1,2,3,4",
                                                                 "--probe", "0,0"], [[1, 2, 3, 4]])
    r.expect_ok("--const c0=... binds parameter a (source)", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "2x2", "--const", "c0=0.5,0,0,1",
                                                               "--probe", "0,0"], [[0.5, 0, 0, 1]])
    r.expect_error("--const c1 does not bind a (in c0)", d, ["render", "--ps", "p.bin", "--quad", "--size", "2x2", "--const", "c1=1,2,3,4",
                                                          "-o", "o.png"], ["pixel shader parameter 'a' has no binding"], out="o.png")

    # 6. --quad with --vs uses the given vertex shader
    d = r.case("quad vs")
    (d / "p.hlsl").write_text(UV_PS)
    (d / "v.hlsl").write_text(MY_VS)
    r.expect_ok("--quad --vs uses the vertex shader", d, ["render", "--ps", "p.hlsl", "--vs", "v.hlsl", "--quad", "--size", "4x4",
                                                        "--probe", "0,0", "--probe", "3,3"], [[0.25, 0.75, 0, 1], [0.25, 0.75, 0, 1]])
    r.expect_ok("--quad without --vs: the pass-through shader", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4",
                                                                  "--probe", "1,3"], [[0.25, 0.75, 0, 1]])

    # 7 and 9. effect parameter defaults; arrays one element per register
    d = r.case("defaults")
    (d / "atten.fx").write_text(ATTEN_FX)
    (d / "s.toml").write_text('effect = "atten.fx"\nsize = [4, 4]\n[mesh]\ntype = "quad"\n[params]\n'
                              "LightPos = [0, 0, 0,  0.5, 0, 0,  0, 0, 0,  0, 0.125, 0]\n")
    r.expect_ok("defaults and float3 LightPos[4] from 12 values", d, ["render", "s.toml", "--probe", "1,1"], [[0.75, 0.625, 0.75, -0.5]])
    (d / "t.toml").write_text('effect = "atten.fx"\nsize = [4, 4]\n[mesh]\ntype = "quad"\n[params]\nAtten = [0, 0, 0]\nScale = 1\n'
                              "LightPos = [[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0, 0, 0], [0, 0.125, 0, 0]]\n")
    r.expect_ok("the scene overrides defaults; LightPos padded to 4 a register", d, ["render", "t.toml", "--probe", "1,1"],
                [[0.5, 0.125, 0, 1]])
    (d / "u.toml").write_text('effect = "atten.fx"\nsize = [4, 4]\n[mesh]\ntype = "quad"\n[params]\nLightPos = [1, 2, 3, 4, 5]\n')
    r.expect_error("wrong value count names the parameter and line", d, ["render", "u.toml", "-o", "o.png"],
                   ["u.toml(6): error: parameter 'LightPos' (float3[4]) takes 12 values, got 5"], out="o.png")
    (d / "p.hlsl").write_text("float4 tint = {0.25, 0.5, 1, 1};\nfloat4 main() : COLOR { return tint; }\n")
    r.expect_ok("defaults of an HLSL --ps source", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "2x2", "--probe", "0,0"],
                [[0.25, 0.5, 1, 1]])

    # 8. relative paths of a scene given without a directory
    d = r.case("relative")
    (d / "toon.fx").write_text(TOON_FX)
    (d / "ramp.png").write_bytes(png_bytes(2, 2, [255, 0, 0]))
    (d / "toon.toml").write_text('effect = "toon.fx"\nsize = [4, 4]\n[mesh]\ntype = "quad"\n[textures.Ramp]\nfile = "ramp.png"\n')
    r.expect_ok("toon.toml with file = \"ramp.png\"", d, ["render", "toon.toml", "--probe", "0,0"], [[1, 0, 0, 1]])
    (d / "tri.obj").write_text("v -1 -1 0.5\nv -1 3 0.5\nv 3 -1 0.5\nf 1 2 3\n")
    (d / "obj.fx").write_text("float4 VS(float4 p : POSITION) : POSITION { return p; }\nfloat4 PS() : COLOR { return float4(0, 1, 0, 1); }\n"
                              "technique T { pass P0 { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }\n")
    (d / "obj.toml").write_text('effect = "obj.fx"\nsize = [4, 4]\ncull = "none"\n[mesh]\ntype = "obj"\nfile = "tri.obj"\n')
    r.expect_ok("obj.toml with file = \"tri.obj\"", d, ["render", "obj.toml", "--probe", "1,1"], [[0, 1, 0, 1]])
    sub = d / "sub"
    sub.mkdir(exist_ok=True)
    shutil.copy(d / "toon.toml", sub / "toon.toml")
    shutil.copy(d / "toon.fx", sub / "toon.fx")
    r.expect_error("a missing texture names the resolved path", d, ["render", "sub/toon.toml", "-o", "o.png"],
                   ["cannot read texture 'sub/ramp.png'"], out="o.png")

    # 10. scene key errors
    scene_errors(r)

    # 11. -o rules and atomic writes
    d = r.case("output")
    (d / "p.hlsl").write_text(UV_PS)
    r.expect_error("no -o and no --probe/--stats", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4"], ["error: no output: give -o"])
    r.expect_ok("--probe without -o says no image was written", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4", "--probe", "0,0"],
                [[0, 0, 0, 1]], stderr_has=["no image written"])
    (d / "dir.png").mkdir(exist_ok=True)
    r.expect_error("-o a directory", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4", "-o", "dir.png"],
                   ["error: cannot write 'dir.png': Is a directory"])
    r.expect_error("-o in a missing directory", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4", "-o", "nodir/o.png"],
                   ["error: cannot write 'nodir/o.png': No such file or directory"])
    r.expect_error("-o with an unknown extension", d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4", "-o", "o.jpg"],
                   ["error: cannot write 'o.jpg': the image must be a .png or a .pfm file"], out="o.jpg")
    (d / "m.hlsl").write_text(MRT_PS)
    (d / "mrt.oC1.png").mkdir(exist_ok=True)
    r.expect_error("all outputs or none (oC1 cannot be written)", d, ["render", "--ps", "m.hlsl", "--quad", "--size", "4x4", "-o", "mrt.png"],
                   ["cannot write 'mrt.oC1.png': Is a directory"], out="mrt.png")
    p = r.run(d, ["render", "--ps", "m.hlsl", "--quad", "--size", "4x4", "-o", "ok.pfm"])
    r.check("MRT: both files written", p.returncode == 0 and (d / "ok.pfm").is_file() and (d / "ok.oC1.pfm").is_file(), p.stderr)
    if (d / "ok.pfm").is_file():
        data = (d / "ok.pfm").read_bytes()
        r.check("PFM size", data.startswith(b"PF\n4 4\n-1.0\n") and len(data) == len(b"PF\n4 4\n-1.0\n") + 4 * 4 * 12, str(len(data)))
    p = r.run(d, ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4", "-o", "ok.png"])
    r.check("PNG written", p.returncode == 0 and (d / "ok.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", p.stderr)

    # 12. --texture on bytecode without a constant table
    d = r.case("noctab")
    bin_ = r.asm(d, "t", NOCTAB_ASM)
    r.expect_error("--texture by name on bytecode without a constant table", d,
                   ["render", "--ps", bin_, "--quad", "--size", "4x4", "--texture", "tex=checker", "-o", "o.png"],
                   ["texture 'tex': 't.bin' has no constant table", "s0="], out="o.png")
    r.expect_ok("--texture s0=... binds by sampler register", d,
                ["render", "--ps", bin_, "--quad", "--size", "4x4", "--texture", "s0=constant", "--probe", "1,1"], [[1, 1, 1, 1]])
    r.expect_error("--texture s3 that no shader declares", d,
                   ["render", "--ps", bin_, "--quad", "--size", "4x4", "--texture", "s3=constant", "-o", "o.png"],
                   ["texture 's3': neither shader declares sampler s3"], out="o.png")
    (d / "p.hlsl").write_text("sampler2D s;\nfloat4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(s, uv); }\n")
    r.expect_error("--texture with a misspelt sampler name", d,
                   ["render", "--ps", "p.hlsl", "--quad", "--size", "4x4", "--texture", "s=constant", "--texture", "ss=checker", "-o", "o.png"],
                   ["texture 'ss' is not a sampler or texture of the shaders"], out="o.png")

    precision_cases(r)

    # 13. --help
    d = r.case("help")
    p = r.run(d, ["render", "--help"])
    r.check("render --help: usage on stdout, exit 0", p.returncode == 0 and p.stdout.startswith("usage: hlslc render") and
            "-o FILE" in p.stdout and not p.stderr, f"rc={p.returncode} {p.stdout[:200]} {p.stderr}")

    for f in r.failures:
        print("FAIL " + f)
    print(f"{r.passed} passed, {len(r.failures)} failed")
    if not r.failures:
        shutil.rmtree(r.root, ignore_errors=True)
    return 1 if r.failures else 0

if __name__ == "__main__":
    sys.exit(main())

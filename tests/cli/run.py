#!/usr/bin/env python3
"""Command-line behaviour of hlslc that is not a listing: options fxc users pass, output files (all or none),
error paths, the subcommands' --help, fit's entry handling, asm's profile check, diagnostics limits.

  run.py --hlslc build/bin/hlslc

Every case asserts an exit status, a message and which files exist afterwards. The shaders are written here.
"""
import argparse, json, os, pathlib, subprocess, sys, tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]

PS = """float4 tint;
float4 main(float2 uv : TEXCOORD0) : COLOR { return tint * uv.x; }
"""
WARN = """float3 f(float4 v) { float3 r = v; return r; }
float4 main(float4 c : COLOR0) : COLOR {
  float2 t = c;
  return float4(f(c) + f(c.yxzw), t.x);
}
"""

FX = """float4x4 k;
float4 PS() : COLOR { return k[0]; }
technique T { pass P0 {
  CullMode = None;
  PixelShader = compile ps_2_0 PS(); } }
"""


def walk_fxo(data):
    """An fx_2_0 walker written from the layout (docs/effects.md; Wine's d3dx_parse_effect), independent of
    hlslc's reader: returns (techniques [(name, [(pass, [(operation, index)])])], parameter names, objects)."""
    import struct
    u32 = lambda at: struct.unpack_from("<I", data, at)[0]
    assert u32(0) == 0xFEFF0901 and u32(4) % 4 == 0 and u32(8) == 0
    base, end = 8, 8 + u32(4)
    def string(off):
        if off == 0:
            return ""
        assert off % 4 == 0 and base + off + 4 <= end
        n = u32(base + off)
        raw = data[base + off + 4: base + off + 4 + n]
        assert len(raw) == n and raw[-1:] == b"\0" and (4 + n + 3) // 4 * 4 + off <= end - base
        assert data[base + off + 4 + n: base + off + (4 + n + 3) // 4 * 4] == b"\0" * ((4 - n % 4) % 4)
        return raw[:-1].decode()
    pos = end
    def take():
        nonlocal pos
        v = u32(pos)
        pos += 4
        return v
    nparams, ntech, _, nobjects = take(), take(), take(), take()
    params = []
    types = {}  # (technique, pass, state) -> (type, class) of the state's typedef
    for _ in range(nparams):
        td, _val, _flags, nanno = take(), take(), take(), take()
        params.append(string(u32(base + td + 8)))
        pos += 8 * nanno
    techs = []
    for _ in range(ntech):
        name, nanno, npass = string(take()), take(), take()
        pos += 8 * nanno
        passes = []
        for _ in range(npass):
            pname, pnanno, nstates = string(take()), take(), take()
            pos += 8 * pnanno
            states = []
            for _ in range(nstates):
                op, index, td, _val = take(), take(), take(), take()
                states.append((op, index))
                types[(len(techs), len(passes), len(states) - 1)] = (u32(base + td), u32(base + td + 4))
            passes.append((pname, states))
        techs.append((name, passes))
    nobj, nres = take(), take()
    for _ in range(nobj):
        oid, size = take(), take()
        assert 0 < oid < nobjects
        pos += (size + 3) // 4 * 4
    for _ in range(nres):
        tech, index, _element, state = take(), take(), take(), take()
        usage, size = take(), take()
        assert usage in (0, 1)
        ptype, pclass = types.get((tech, index, state), (None, None))
        if usage == 0 and pclass is not None and pclass < 4:
            expression(data[pos:pos + size])  # a numeric state computed by FXLC code
        pos += (size + 3) // 4 * 4
    assert pos == len(data), (pos, len(data))
    return techs, params, nobjects


def expression(blob):
    """An FXLC expression blob as d3dx9's preshader reader walks it: the version token 0x46580200, comment
    sections (0xFFFE | dwords << 16, then a fourcc) holding CTAB, CLIT and FXLC, the end token 0x0000FFFF; the
    instruction count and each instruction's operands (3 dwords) exactly fill the FXLC section."""
    import struct
    assert len(blob) % 4 == 0 and len(blob) >= 8
    w = struct.unpack("<%dI" % (len(blob) // 4), blob)
    assert w[0] == 0x46580200 and w[-1] == 0x0000FFFF, (hex(w[0]), hex(w[-1]))
    at, sections = 1, {}
    while at < len(w) - 1:
        assert w[at] & 0xFFFF == 0xFFFE
        n = w[at] >> 16
        sections[w[at + 1]] = w[at + 2: at + 1 + n]
        at += 1 + n
    assert at == len(w) - 1
    assert set(sections) == {0x42415443, 0x54494C43, 0x434C5846}, sections.keys()  # CTAB, CLIT, FXLC
    clit = sections[0x54494C43]
    assert clit[0] % 4 == 0 and len(clit) == 1 + 2 * clit[0]
    code = sections[0x434C5846]
    p = 1
    for _ in range(code[0]):
        assert 1 <= code[p] & 0xFFFF <= 4
        p += 2 + 3 * (code[p + 1] + 1)
    assert p == len(code), (p, len(code))


def run(hlslc, args, cwd, timeout=60):
    env = dict(os.environ, NO_COLOR="1")
    p = subprocess.run([hlslc] + args, cwd=cwd, capture_output=True, env=env, timeout=timeout)
    return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace"), p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    args = ap.parse_args()
    hlslc = str(pathlib.Path(args.hlslc).resolve())
    failures = []
    count = 0

    def check(name, cond, detail=""):
        nonlocal count
        count += 1
        if not cond:
            failures.append(f"{name}: {detail}")

    with tempfile.TemporaryDirectory() as d:
        tmp = pathlib.Path(d)
        (tmp / "ps.hlsl").write_text(PS)
        (tmp / "warn.hlsl").write_text(WARN)

        # Unknown options are errors that name them, not a second input file.
        for opt in ("/Qfoo", "/Fx", "-Zz", "/Qstrip_everything"):
            r = run(hlslc, ["/T", "ps_2_0", opt, "ps.hlsl"], tmp)
            check(f"unknown option {opt}", r[0] == 2 and f"unknown option '{opt}'" in r[2] and "more than one" not in r[2], r[2])
        r = run(hlslc, ["/TT", "ps.hlsl"], tmp)
        check("/TT names the bad profile", r[0] != 0 and "unknown target profile 'T'" in r[2], r[2])
        # A '/' path with more than one component is a file, as before.
        r = run(hlslc, ["/T", "ps_2_0", str(tmp / "ps.hlsl")], tmp)
        check("absolute path input", r[0] == 0, r[2])

        # fxc options without an effect in hlslc warn, and the compile still succeeds.
        for opt in ("/Zi", "/Vd", "/Op", "/Ges", "/Gis", "/No", "/Cc"):
            r = run(hlslc, ["/T", "ps_2_0", opt, "ps.hlsl"], tmp)
            check(f"{opt} warns", r[0] == 0 and "warning" in r[2] and opt in r[2] and "has no effect" in r[2], r[2])
        for opt in ("/Gfa", "/Gfp", "/Qstrip_debug"):
            r = run(hlslc, ["/T", "ps_2_0", opt, "ps.hlsl"], tmp)
            check(f"{opt} accepted silently", r[0] == 0 and r[2] == "", r[2])

        # /Ni numbers the instructions (not the declarations); the listing still assembles.
        r = run(hlslc, ["/T", "ps_2_0", "/Ni", "ps.hlsl", "/Fc", "ni.asm"], tmp)
        ni = (tmp / "ni.asm").read_text() if (tmp / "ni.asm").exists() else ""
        code = [l for l in ni.splitlines() if l.startswith("    ") and not l.strip().startswith("//")]
        check("/Ni numbers", r[0] == 0 and any(l.endswith("// 0") for l in code) and any(l.endswith("// 1") for l in code)
              and not any("dcl" in l and "//" in l for l in code), ni)
        r = run(hlslc, ["asm", "ni.asm", "-o", "ni.bin"], tmp)
        check("/Ni listing assembles", r[0] == 0 and (tmp / "ni.bin").exists(), r[2])

        # /Fe writes the diagnostics to a file, on failure too.
        (tmp / "bad.hlsl").write_text("float4 main() : COLOR { return undeclared; }\n")
        r = run(hlslc, ["/T", "ps_2_0", "/Fe", "errs.txt", "bad.hlsl"], tmp)
        errs = (tmp / "errs.txt").read_text() if (tmp / "errs.txt").exists() else ""
        check("/Fe on failure", r[0] == 1 and "X3004" in errs and "bad.hlsl(1," in errs, errs + r[2])
        r = run(hlslc, ["/T", "ps_2_0", "/Fe", "warns.txt", "warn.hlsl"], tmp)
        warns = (tmp / "warns.txt").read_text() if (tmp / "warns.txt").exists() else ""
        check("/Fe with warnings", r[0] == 0 and warns.count("X3206") == 2, warns)

        # /Vi traces includes.
        (tmp / "inc").mkdir()
        (tmp / "inc" / "common.fxh").write_text("float4 tint;\n")
        (tmp / "vi.hlsl").write_text('#include "common.fxh"\nfloat4 main() : COLOR { return tint; }\n')
        r = run(hlslc, ["/T", "ps_2_0", "/Vi", "/I", "inc", "vi.hlsl"], tmp)
        check("/Vi", r[0] == 0 and 'vi.hlsl(1): #include "common.fxh" -> inc/common.fxh' in r[2], r[2])

        # /Gec compiles ps_1_x as ps_2_0, as fxc's backwards-compatibility mode does.
        r = run(hlslc, ["/T", "ps_1_1", "/Gec", "ps.hlsl"], tmp)
        check("/Gec upgrades ps_1_1", r[0] == 0 and "\n    ps_2_0\n" in r[1], r[1] + r[2])

        # /Qstrip_reflect: the bytecode has no CTAB and is smaller.
        r1 = run(hlslc, ["/T", "ps_2_0", "ps.hlsl", "/Fo", "full.bin"], tmp)
        r2 = run(hlslc, ["/T", "ps_2_0", "/Qstrip_reflect", "ps.hlsl", "/Fo", "strip.bin"], tmp)
        full = (tmp / "full.bin").read_bytes() if (tmp / "full.bin").exists() else b""
        strip = (tmp / "strip.bin").read_bytes() if (tmp / "strip.bin").exists() else b""
        check("/Qstrip_reflect", r1[0] == 0 and r2[0] == 0 and b"CTAB" in full and b"CTAB" not in strip
              and 0 < len(strip) < len(full), r2[2])
        r = run(hlslc, ["disasm", "strip.bin"], tmp)
        check("stripped bytecode disassembles", r[0] == 0 and "mul" in r[1], r[2])

        # Output files: a directory is an error naming it; one failing output means none is written.
        r = run(hlslc, ["/T", "ps_2_0", "ps.hlsl", "/Fo", str(tmp)], tmp)
        check("/Fo directory", r[0] == 1 and f"cannot write '{tmp}'" in r[2] and "directory" in r[2], r[2])
        (tmp / "keep.bin").write_bytes(b"old")
        r = run(hlslc, ["/T", "ps_2_0", "ps.hlsl", "/Fo", "keep.bin", "/Fc", "no/such/dir/x.asm"], tmp)
        check("all outputs or none", r[0] == 1 and (tmp / "keep.bin").read_bytes() == b"old"
              and "no/such/dir/x.asm" in r[2] and "No such file or directory" in r[2]
              and not list(tmp.glob("*.hlslc-tmp*")), r[2])
        r = run(hlslc, ["/T", "ps_2_0", "/P", str(tmp), "ps.hlsl"], tmp)
        check("/P directory", r[0] == 1 and "directory" in r[2], r[2])

        # /P names the file in #line.
        r = run(hlslc, ["/T", "ps_2_0", "/P", "pp.txt", "vi.hlsl", "/I", "inc"], tmp)
        pp = (tmp / "pp.txt").read_text() if (tmp / "pp.txt").exists() else ""
        check("/P #line names files", '#line 1 "inc/common.fxh"' in pp and '"vi.hlsl"' in pp, pp)

        # /WX: each warning once, as an error.
        r = run(hlslc, ["/T", "ps_2_0", "/WX", "warn.hlsl"], tmp)
        check("/WX prints each problem once", r[0] == 1 and r[2].count("X3206") == 2 and "warning" not in r[2], r[2])

        # Diagnostics: a flood stops (X9004); the JSON form is valid JSON even for NUL and invalid UTF-8.
        junk = bytes((i * 37 + 11) % 256 for i in range(100_000))
        (tmp / "junk.hlsl").write_bytes(junk)
        r = run(hlslc, ["/T", "ps_2_0", "junk.hlsl"], tmp)
        check("garbage stops after the error limit", r[0] == 1 and len(r[2].splitlines()) < 60 and "X9004" in r[2],
              f"{len(r[2].splitlines())} lines")
        check("no raw control bytes", not any(b < 0x20 and b not in (9, 10) for b in r[3]), repr(r[3][:200]))
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=json", "junk.hlsl"], tmp)
        try:
            diags = json.loads(r[3].decode("utf-8"))
            check("json diagnostics parse", r[0] == 1 and len(diags) <= 51 and diags[-1]["code"] == "X9004", str(diags[-1]))
        except (ValueError, UnicodeDecodeError) as e:
            check("json diagnostics parse", False, f"{e}: {r[3][:300]!r}")

        # Deep nesting: a located error, no crash.
        (tmp / "deep.hlsl").write_text("float4 main(float4 c : COLOR0) : COLOR { return " + "(" * 10000 + "c"
                                       + ")" * 10000 + "; }\n")
        r = run(hlslc, ["/T", "ps_2_0", "deep.hlsl"], tmp)
        check("deep nesting", r[0] == 1 and "deep.hlsl(1," in r[2] and "X3095" in r[2], r[2])

        # Subcommands: --help prints usage and exits 0.
        for sub in ("fit", "asm", "disasm", "serve"):
            r = run(hlslc, [sub, "--help"], tmp)
            check(f"{sub} --help", r[0] == 0 and "usage: hlslc " + sub in r[1], r[1] + r[2])

        # fit: a missing entry is X3501 and a failure; a plain file fits main; the stage is named.
        r = run(hlslc, ["fit", "-E", "NOPE", str(ROOT / "samples/phong.fx")], tmp)
        check("fit -E NOPE", r[0] == 1 and "X3501" in r[2] and "'NOPE'" in r[2], r[1] + r[2])
        r = run(hlslc, ["fit", "ps.hlsl"], tmp)
        check("fit plain HLSL", r[0] == 0 and r[1].startswith("ps.hlsl: pixel shader: main\n") and "vs_1_1" not in r[1],
              r[1] + r[2])
        r = run(hlslc, ["fit", "-E", "VS", str(ROOT / "samples/phong.fx")], tmp)
        check("fit -E VS", r[0] == 0 and ": vertex shader: VS" in r[1] and "ps_2_0" not in r[1], r[1] + r[2])

        # fx_2_0 /Fo: the effect binary (tag 0xFEFF0901); hlslc disasm lists it; bad .fxo files are errors.
        (tmp / "e.fx").write_text(FX)
        r = run(hlslc, ["/T", "fx_2_0", "e.fx", "/Fo", "e.fxo"], tmp)
        data = (tmp / "e.fxo").read_bytes() if (tmp / "e.fxo").exists() else b""
        check("fx_2_0 /Fo writes the effect binary", r[0] == 0 and data[:4] == b"\x01\x09\xff\xfe" and len(data) % 4 == 0, r[2])
        try:
            walked = walk_fxo(data)
        except Exception as e:  # noqa: BLE001 - any failure
            walked = repr(e)
        # technique T, pass P0: CullMode (8) = None, PixelShader (147); parameter k; objects 0 (unused), 1 (shader)
        check("the .fxo layout walked independently", walked == ([("T", [("P0", [(8, 0), (147, 0)])])], ["k"], 2), walked)
        # every sample: the techniques and passes its source declares (read with a regex here), each pass's
        # VertexShader (146) and PixelShader (147) states
        import re
        for fx in sorted((ROOT / "samples").glob("*.fx")):
            src = fx.read_text()
            want = [(t, [(p, [(146, 0), (147, 0)]) for p in re.findall(r"\bpass\s+(\w+)", body)])
                    for t, body in re.findall(r"^technique\s+(\w+)\s*\{(.*?)^\}", src, re.M | re.S)]
            out = tmp / (fx.stem + ".fxo")
            r = run(hlslc, ["/T", "fx_2_0", str(fx), "/Fo", str(out)], tmp)
            try:
                got = walk_fxo(out.read_bytes())[0]
            except Exception as e:  # noqa: BLE001 - any failure
                got = repr(e)
            check(f"{fx.name} .fxo techniques and passes", r[0] == 0 and want and got == want, f"{got} vs {want} {r[2]}")
        # the states beyond literal render states (tests/golden/effect_expressions.fx): transforms, shader
        # constants, Sampler[n], NULL shaders, parameter references and FXLC expressions (walked by expression())
        ex = ROOT / "tests" / "golden" / "effect_expressions.fx"
        r = run(hlslc, ["/T", "fx_2_0", str(ex), "/Fo", "ex.fxo"], tmp)
        try:
            got = walk_fxo((tmp / "ex.fxo").read_bytes())[0]
        except Exception as e:  # noqa: BLE001 - any failure
            got = repr(e)
        want = [("Literals", [("Transforms", [(125, 1), (124, 0), (126, 2), (148, 4), (148, 8), (155, 12), (160, 3),
                                               (157, 2), (158, 0), (178, 0), (178, 1), (146, 0), (147, 0)])]),
                ("Computed", [("FromParameters", [(0, 0), (10, 0), (16, 0), (20, 0), (18, 0), (19, 0), (6, 0),
                                                  (133, 0), (135, 0), (125, 0), (148, 0), (146, 0), (147, 0)])])]
        check("effect_expressions.fx .fxo walked", r[0] == 0 and got == want, f"{got} {r[2]}")
        r = run(hlslc, ["disasm", "e.fxo"], tmp)
        check("disasm of an .fxo", r[0] == 0 and "technique T" in r[1] and "pass P0" in r[1] and
              "CullMode = NONE (1);" in r[1] and "ps_2_0" in r[1], r[1] + r[2])
        for name, blob in (("short.fxo", data[:40]), ("tagonly.fxo", data[:4]),
                           ("garbage.fxo", b"\x01\x09\xff\xfe" + bytes(range(7, 250, 3))),
                           ("bigsize.fxo", data[:4] + b"\xf0\xff\xff\x7f" + data[8:])):
            (tmp / name).write_bytes(blob)
            r = run(hlslc, ["disasm", name], tmp)
            check(f"disasm {name}", r[0] == 1 and "malformed fx_2_0 effect: offset 0x" in r[2] and r[1] == "", r[1] + r[2])
        r = run(hlslc, ["/T", "fx_2_0", "e.fx", "/Fh", "e.h"], tmp)
        check("fx_2_0 /Fh", r[0] == 0 and "{\n      1,   9, 255, 254," in (tmp / "e.h").read_text(), r[2])
        (tmp / "bad.fx").write_text(FX.replace("CullMode = None;", "ViewTransform = k % 2;"))
        r = run(hlslc, ["/T", "fx_2_0", "bad.fx", "/Fo", "bad.fxo"], tmp)
        check("fx_2_0 /Fo X9001", r[0] == 1 and "bad.fx(4," in r[2] and
              "error X9001: not supported by hlslc: the operator '%' in the value of the state 'ViewTransform'" in r[2]
              and not (tmp / "bad.fxo").exists(), r[2])

        # asm: the program must fit the profile of its version line.
        (tmp / "r40.asm").write_text("ps_2_0\nmov r40, c0\nmov oC0, r40\n")
        r = run(hlslc, ["asm", "r40.asm", "-o", "r40.bin"], tmp)
        check("asm r40 at ps_2_0", r[0] == 1 and "X4560" in r[2] and not (tmp / "r40.bin").exists(), r[2])
        (tmp / "r11.asm").write_text("ps_2_0\nmov r11, c0\nmov oC0, r11\n")
        r = run(hlslc, ["asm", "r11.asm", "-o", "r11.bin"], tmp)
        check("asm r11 at ps_2_0", r[0] == 0 and (tmp / "r11.bin").exists(), r[2])

    for f in failures:
        print("FAIL:", f)
    print(f"{count - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

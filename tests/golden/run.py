#!/usr/bin/env python3
"""Golden tests for hlslc.

  samples: every line of tests/golden/samples.list compiles an entry point (or a whole effect with fx_2_0);
           the listing must equal <input>.<entry>.<profile>.asm and the diagnostics <...>.diag, next to the input.
           The /Fo bytecode must disassemble (hlslc disasm) to the listing's instructions.
  effects: every file of tests/golden/effects.list compiles with /T fx_2_0 /Fo to an effect binary whose
           `hlslc disasm` listing must equal <input>.fxo.txt, next to the input.
  errors:  every tests/errors/*.hlsl names its flags on line 1 ("// flags: ..."); its diagnostics must equal
           <file>.expected.diag. A failing case must exit non-zero and leave an existing /Fo file untouched.

  run.py --hlslc build/bin/hlslc [--update]     (--update rewrites the expectations; review them with git diff)
"""
import argparse, difflib, json, os, pathlib, shlex, subprocess, sys, tempfile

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

def cli_tests(hlslc, tmp, update, failures):
    """The command line: prefixes, glued values, paths, response files, formats, output files."""
    n = 0
    def check(name, cond, detail=""):
        nonlocal n
        n += 1
        if not cond:
            failures.append(f"cli: {name} {detail}")
    ref = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "samples/phong.fx"], ROOT)
    check("reference compile", ref[0] == 0, ref[2])
    listing = lambda out: out.split("//\n", 3)[-1]  # drop the header that echoes the command line
    for args in (["/Tps_2_0", "/EPS", "samples/phong.fx"], ["-T", "ps_2_0", "-E", "PS", "samples/phong.fx"],
                 ["-Tps_2_0", "-EPS", "--", "samples/phong.fx"], ["/T:ps_2_0", "/E:PS", "samples/phong.fx"]):
        r = run(hlslc, args, ROOT)
        check(" ".join(args), r[0] == 0 and listing(r[1]) == listing(ref[1]), r[2])
    absolute = str(ROOT / "samples/phong.fx")
    out = tmp / "abs.bin"
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", absolute, "/Fo", str(out)], tmp)
    check("absolute paths as file arguments", r[0] == 0 and out.exists() and out.stat().st_size > 0, r[2])
    rsp = tmp / "args.rsp"
    rsp.write_text(f'/T ps_2_0\n/E PS\n"{absolute}"\n')
    r = run(hlslc, ["@" + str(rsp)], tmp)
    check("@responsefile", r[0] == 0 and listing(r[1]) == listing(ref[1]), r[2])
    r = run(hlslc, ["--version"], ROOT)
    check("--version", r[0] == 0 and r[1].startswith("hlslc "))
    r = run(hlslc, ["--help"], ROOT)
    check("--help", r[0] == 0 and "/Fo" in r[1])
    r = run(hlslc, ["/T", "ps_2_0", "--no-such-option", "samples/phong.fx"], ROOT)
    check("unknown option exits 2", r[0] == 2 and "unknown option" in r[2])
    r = run(hlslc, ["/E", "PS", "samples/phong.fx"], ROOT)
    check("missing /T", r[0] == 2 and "target profile" in r[2])
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "samples/nope.fx"], ROOT)
    check("missing input file", r[0] == 1 and "X1507" in r[2])
    # /WX turns the X3206 warnings into errors and writes nothing
    out = tmp / "wx.asm"
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "/WX", "samples/phong.fx", "/Fc", str(out)], ROOT)
    check("/WX", r[0] == 1 and "error X3206" in r[2] and not out.exists(), r[2])
    # colour never without a terminal, never with NO_COLOR even when forced
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "--color=always", "samples/phong.fx"], ROOT)
    check("NO_COLOR wins", "\x1b[" not in r[2])
    # machine-readable diagnostics
    r = run(hlslc, ["/T", "ps_1_1", "/E", "PS", "--diagnostics-format=json", "samples/phong.fx"], ROOT)
    try:
        import json
        diags = json.loads(r[2])
        check("json diagnostics", r[0] == 1 and any(d["code"] == "X4532" and d["line"] == 33 for d in diags))
    except ValueError as e:
        check("json diagnostics parse", False, str(e) + r[2])
    r = run(hlslc, ["/T", "ps_1_1", "/E", "PS", "--diagnostics-format=clang", "samples/phong.fx"], ROOT)
    n += 1
    compare(ROOT / "tests/cli/phong_ps11.clang.diag", r[2], update, failures)
    # /P preprocesses, /Fh writes a header named by /Vn, /Gpp marks _pp
    r = run(hlslc, ["/P", str(tmp / "pp.fx"), "/D", "LIGHTS=2", "tests/cli/pp_input.fx"], ROOT)
    check("/P", r[0] == 0, r[2])
    n += 1
    compare(ROOT / "tests/cli/pp_input.fx.expected.pp", (tmp / "pp.fx").read_text() if (tmp / "pp.fx").exists() else "", update, failures)
    r = run(hlslc, ["/T", "ps_2_0", "/E", "PS", "/Gpp", "samples/diffuse.fx", "/Fh", str(tmp / "d.h"), "/Vn", "g_Diffuse"], ROOT)
    check("/Fh /Vn /Gpp", r[0] == 0 and (tmp / "d.h").exists(), r[2])
    if (tmp / "d.h").exists():
        text = (tmp / "d.h").read_text()
        check("/Fh content", "const BYTE g_Diffuse[] =" in text and "mad_pp" in text and text.startswith("#if 0"))
    # rendering from the command line
    png = tmp / "a.png"
    r = run(hlslc, ["render", "samples/phong.toml", "-o", str(png)], ROOT)
    r2 = run(hlslc, ["render", "samples/phong.toml", "-o", str(tmp / "b.png")], ROOT)
    check("render is deterministic", r[0] == 0 and r2[0] == 0 and png.read_bytes() == (tmp / "b.png").read_bytes(), r[2])
    shader = tmp / "tex.hlsl"
    shader.write_text("sampler2D s;\nfloat4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(s, uv); }\n")
    r = run(hlslc, ["render", "--ps", f"{shader}:main", "--quad", "--size", "256x256", "--texture", f"s={png}", "--probe", "128,128"], ROOT)
    ref = run(hlslc, ["render", "samples/phong.toml", "--probe", "128,128"], ROOT)
    try:
        got = json.loads(r[1].splitlines()[0])["rgba"]
        want = json.loads(ref[1].splitlines()[0])["rgba"]
        check("a PNG file as a texture", all(abs(g - min(1.0, max(0.0, w))) < 0.01 for g, w in zip(got[:3], want[:3])), f"{got} vs {want}")
    except (IndexError, ValueError) as e:
        check("a PNG file as a texture", False, f"{e} {r[2]}")
    mrt = tmp / "mrt.hlsl"
    mrt.write_text("struct O { float4 c0 : COLOR0; float4 c1 : COLOR1; };\n"
                   "O main(float2 uv : TEXCOORD0) { O o; o.c0 = float4(uv, 0, 1); o.c1 = float4(1, 0, uv.x, 1); return o; }\n")
    r = run(hlslc, ["render", "--ps", f"{mrt}:main", "--quad", "--size", "8x8", "-o", str(tmp / "mrt.png")], ROOT)
    check("oC1 goes to out.oC1.png", r[0] == 0 and (tmp / "mrt.oC1.png").exists(), r[2])
    obj = tmp / "ps.bin"
    r = run(hlslc, ["/T", "ps_2_0", "/E", "main", str(shader), "/Fo", str(obj)], ROOT)
    r = run(hlslc, ["render", "--ps", str(obj), "--quad", "--texture", "s=constant", "--probe", "0,0"], ROOT)
    check("compiled bytecode as --ps", r[0] == 0 and json.loads(r[1].splitlines()[0])["rgba"] == [1, 1, 1, 1], r[1] + r[2])
    r = run(hlslc, ["render", "samples/phong.toml", "--const", "vecLightDri=1,0,0,0"], ROOT)
    check("unknown parameter names itself", r[0] == 1 and "vecLightDri" in r[2], r[2])
    scene = tmp / "missing.toml"
    scene.write_text((ROOT / "samples/phong.toml").read_text().replace('vecEye = "VIEWPOSITION"\n', "").replace(
        'effect = "phong.fx"', f'effect = "{ROOT / "samples/phong.fx"}"'))
    r = run(hlslc, ["render", str(scene)], ROOT)
    check("a missing binding names the parameter", r[0] == 1 and "vecEye" in r[2] and "no binding" in r[2], r[2])
    bad = tmp / "bad.bin"
    bad.write_bytes(b"\x00\x02\xff\xff\x01\x00\x00\x02")
    r = run(hlslc, ["render", "--ps", str(bad), "--quad"], ROOT)
    check("malformed bytecode is rejected with its token offset", r[0] == 1 and "token" in r[2], r[2])
    return n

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
        src, entry, profile, *flags = line.split()  # flags: extra options (e.g. /Gfp), not in the file name
        count += 1
        stem = f"{src}.{entry if entry != '-' else 'all'}.{profile}"
        args = ["/T", profile] + ([] if entry == "-" else ["/E", entry]) + flags + [src]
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
            # the listing assembles back to the same bytes, less the constant table
            asm_in, asm_out = tmp / "l.asm", tmp / "l.bin"
            asm_in.write_text(out)
            rc4, _, err4 = run(hlslc, ["asm", str(asm_in), "-o", str(asm_out)], ROOT)
            rc5, dis2, _ = run(hlslc, ["disasm", str(asm_out)], ROOT) if rc4 == 0 else (1, "", "")
            if rc4 or rc5 or body(dis2) != body(out):
                failures.append(f"{stem}: asm -> bin -> asm round trip differs\n{err4}")

    # a switch and its twin X_ifchain.hlsl (the if / else-if chain it lowers to, written by hand): the same slots
    slots = {}
    for line in (ROOT / "tests/golden/samples.list").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            src, entry, profile = line.split()[:3]
            asm = ROOT / f"{src}.{entry if entry != '-' else 'all'}.{profile}.asm"
            found = [l for l in asm.read_text().splitlines() if "instruction slots used" in l] if asm.exists() else []
            slots[(src, entry, profile)] = found[-1] if found else None
    for (src, entry, profile), used in slots.items():
        if not src.endswith("_ifchain.hlsl"):
            continue
        twin = (src.replace("_ifchain.hlsl", ".hlsl"), entry, profile)
        if twin in slots and slots[twin] != used:
            failures.append(f"{src} {profile}: '{used}', but its switch {twin[0]}: '{slots[twin]}'")

    # effect binaries: /T fx_2_0 /Fo, then `hlslc disasm` of the .fxo must equal <input>.fxo.txt
    for line in (ROOT / "tests/golden/effects.list").read_text().splitlines():
        src = line.split("#", 1)[0].strip()
        if not src:
            continue
        count += 1
        fxo = tmp / "effect.fxo"
        if fxo.exists():
            fxo.unlink()
        rc, _, err = run(hlslc, ["/T", "fx_2_0", src, "/Fo", str(fxo)], ROOT)
        if rc != 0 or not fxo.exists():
            failures.append(f"{src}: /T fx_2_0 /Fo failed (exit {rc})\n{err}")
            continue
        rc, listing, err = run(hlslc, ["disasm", str(fxo)], ROOT)
        if rc != 0:
            failures.append(f"{src}: disasm of the .fxo failed (exit {rc})\n{err}")
        compare(ROOT / (src + ".fxo.txt"), listing, a.update, failures)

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

    # fit reports: every sample, the 65-slot boundary shader, and one device
    fits = [(["fit", str(f.relative_to(ROOT))], f.with_suffix(f.suffix + ".fit")) for f in sorted((ROOT / "samples").glob("*.fx"))]
    fits.append((["fit", "tests/fit/slots65.hlsl", "-E", "main", "--stage", "ps"], ROOT / "tests/fit/slots65.hlsl.fit"))
    fits.append((["fit", "tests/fit/taps.hlsl", "-E", "main", "--stage", "ps"], ROOT / "tests/fit/taps.hlsl.fit"))
    fits.append((["fit", "tests/fit/taps.hlsl", "-E", "warped", "--stage", "ps"], ROOT / "tests/fit/taps.hlsl.warped.fit"))
    fits.append((["fit", "samples/phong.fx", "--caps", "profiles/caps/ati_radeon_9700.toml"], ROOT / "tests/fit/phong.radeon9700.fit"))
    # an effect whose passes pass uniform arguments: each compile with its own arguments (issue 8)
    fits.append((["fit", "tests/reflect/variants.fx"], ROOT / "tests/fit/variants.fx.fit"))
    fits.append((["fit", "--profiles"], ROOT / "tests/fit/profiles.txt"))
    for args, golden in fits:
        count += 1
        rc, out, err = run(hlslc, args, ROOT)
        if rc != 0:
            failures.append(f"{' '.join(args)}: exit {rc}\n{err}")
        compare(golden, out, a.update, failures)
    rc, out, err = run(hlslc, ["fit", "samples/phong.fx", "--json"], ROOT)
    count += 1
    try:
        import json as _json
        doc = _json.loads(out)
        ps = [e for e in doc if e["stage"] == "pixel"][0]
        rows = {r["profile"]: r for r in ps["profiles"]}
        ok = (ps["lowest"] == "ps_2_0" and rows["ps_2_0"]["fits"] and rows["ps_2_0"]["slots"] == 22 and
              all(not rows[p]["fits"] and "X4532" in rows[p]["reason"] for p in ("ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4")))
        if not ok:
            failures.append("fit --json: unexpected content\n" + out)
    except Exception as e:  # noqa: BLE001 - report any parse problem as a failure
        failures.append(f"fit --json: {e}\n{out}")

    count += cli_tests(hlslc, tmp, a.update, failures)

    for f in failures:
        print("FAIL:", f)
    passed = count - len(failures)
    print(f"{max(passed, 0)} passed, {len(failures)} failed")
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())

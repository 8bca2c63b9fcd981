#!/usr/bin/env python3
"""hlslc reflect: golden JSON next to each input, and the error cases.

Each input (*.fx, *.fxh, *.hlsl, *.asm) names how it is reflected in its first comment lines:
  // reflect: /E VS /T vs_2_0           hlslc reflect <input> <options>  (no options: the effect / parameters)
  // reflect-bytecode: /E VS /T vs_1_1  hlslc <options> /Fo tmp.bin <input>, then hlslc reflect tmp.bin
  ; reflect-bytecode: ...               (.asm) hlslc asm <input> -o tmp.bin, then hlslc reflect tmp.bin
The expected output is <input>.json; "file" is compared without its directory. --update rewrites the goldens
(review every change by hand against the source: registers, counts, defaults).
"""
import argparse
import json
import os
import re
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60)


def directive(path):
    with open(path, encoding="utf-8") as f:
        for line in f.read().splitlines()[:3]:
            m = re.match(r"\s*(?://|;)\s*(reflect|reflect-bytecode):\s*(.*)$", line)
            if m:
                opts = m.group(2)
                opts = "" if opts.startswith("(") else opts
                return m.group(1), opts.split()
    return None, []


def reflect_input(hlslc, path, tmp):
    mode, opts = directive(path)
    if mode is None:
        return None, f"{path}: no '// reflect:' line"
    if mode == "reflect":
        r = run([hlslc, "reflect", path] + opts)
    else:
        binary = os.path.join(tmp, os.path.basename(path) + ".bin")
        if path.endswith(".asm"):
            c = run([hlslc, "asm", path, "-o", binary])
        else:
            c = run([hlslc] + opts + ["/nologo", "/Fo", binary, path])
        if c.returncode != 0:
            return None, f"{path}: building the bytecode failed:\n{c.stderr}"
        r = run([hlslc, "reflect", binary])
    if r.returncode != 0:
        return None, f"{path}: hlslc reflect failed ({r.returncode}):\n{r.stderr}"
    try:
        doc = json.loads(r.stdout)
    except json.JSONDecodeError as e:
        return None, f"{path}: output is not JSON: {e}"
    if "file" in doc:
        doc["file"] = os.path.basename(doc["file"])
    return doc, None


def goldens(hlslc, update):
    failures = 0
    inputs = sorted(f for f in os.listdir(HERE) if f.endswith((".fx", ".fxh", ".hlsl", ".asm")))
    with tempfile.TemporaryDirectory() as tmp:
        for name in inputs:
            path = os.path.join(HERE, name)
            doc, err = reflect_input(hlslc, path, tmp)
            if err:
                print("FAIL", err)
                failures += 1
                continue
            golden = path + ".json"
            text = json.dumps(doc, indent=2) + "\n"
            if update:
                with open(golden, "w", encoding="utf-8") as f:
                    f.write(text)
                print("updated", name + ".json")
                continue
            if not os.path.exists(golden):
                print("FAIL", name, "has no golden (run with --update, then review it)")
                failures += 1
                continue
            with open(golden, encoding="utf-8") as f:
                want = json.load(f)
            if want != doc:
                print("FAIL", name, "differs from", name + ".json")
                got = text.splitlines()
                exp = (json.dumps(want, indent=2) + "\n").splitlines()
                import difflib
                for line in list(difflib.unified_diff(exp, got, "expected", "got", lineterm=""))[:60]:
                    print("   ", line)
                failures += 1
            else:
                print("ok  ", name)
    return failures


def expect_error(hlslc, label, args, code, needles, out=None):
    r = run([hlslc, "reflect"] + args)
    problems = []
    if r.returncode != code:
        problems.append(f"exit {r.returncode}, expected {code}")
    for n in needles:
        if n not in r.stderr:
            problems.append(f"stderr lacks {n!r}")
    if r.stdout:
        problems.append("printed output on failure")
    if out is not None and os.path.exists(out):
        with open(out, "rb") as f:
            if f.read() != b"keep":
                problems.append(f"{out} was changed on failure")
    if problems:
        print("FAIL", label + ":", "; ".join(problems), "\n   stderr:", r.stderr.strip())
        return 1
    print("ok  ", label)
    return 0


def errors(hlslc):
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        def write(name, data):
            p = os.path.join(tmp, name)
            with open(p, "wb") as f:
                f.write(data)
            return p

        out = write("out.json", b"keep")
        # A compile error prints as the compiler's diagnostic; nothing is written.
        bad = write("bad.fx", b"float4 Color;\nfloat4 PS() : COLOR { return Colour; }\n"
                              b"technique T { pass P { PixelShader = compile ps_2_0 PS(); } }\n")
        failures += expect_error(hlslc, "compile error", [bad, "-o", out], 1,
                                 ["bad.fx(2,30", "error X3004", "reflection failed"], out)
        # A syntax error in a source without techniques (the parameters-only path) too.
        syn = write("syntax.hlsl", b"float4 a = ;\n")
        failures += expect_error(hlslc, "syntax error", [syn, "-o", out], 1, ["syntax.hlsl(1,", "error X3000"], out)
        # /E without /T is a usage error.
        failures += expect_error(hlslc, "/E without /T", [syn, "/E", "main"], 2, ["/E needs /T"])
        # Bytecode: compile one shader, then cut it short and corrupt it.
        src = write("s.hlsl", b"float4 Tint;\nfloat4 main() : COLOR { return Tint; }\n")
        binary = os.path.join(tmp, "s.pso")
        c = run([hlslc, "/T", "ps_2_0", "/Fo", binary, src])
        if c.returncode != 0:
            print("FAIL could not compile the bytecode input:", c.stderr)
            return failures + 1
        with open(binary, "rb") as f:
            data = f.read()
        cut = write("cut.pso", data[: len(data) - 8])
        failures += expect_error(hlslc, "truncated bytecode", [cut, "-o", out], 1,
                                 ["cut.pso: error: not valid Direct3D 9 bytecode"], out)
        garbage = write("garbage.bin", struct.pack("<I", 0xFFFF0200) + bytes(range(7, 47)))
        failures += expect_error(hlslc, "garbage after a version token", [garbage, "-o", out], 1,
                                 ["garbage.bin: error: not valid Direct3D 9 bytecode: token 1"], out)
        # A constant table whose constant count points past its end.
        words = list(struct.unpack(f"<{len(data) // 4}I", data))
        assert words[2] == 0x42415443, "CTAB expected after the version token"
        words[3 + 3] = 1000  # D3DXSHADER_CONSTANTTABLE.Constants
        broken = write("ctab.pso", struct.pack(f"<{len(words)}I", *words))
        failures += expect_error(hlslc, "malformed constant table", [broken, "-o", out], 1,
                                 ["malformed constant table: 1000 constants"], out)
        failures += expect_error(hlslc, "missing file", [os.path.join(tmp, "none.fx")], 1, ["error X1507"])
        failures += expect_error(hlslc, "bytecode with /T", [binary, "/T", "ps_2_0"], 2, ["this file is bytecode"])
        h = run([hlslc, "reflect", "--help"])
        helped = h.returncode == 0 and h.stdout.startswith("usage: hlslc reflect")
        print("ok  " if helped else "FAIL", "reflect --help")
        failures += 0 if helped else 1
        # -o writes the same JSON that stdout shows.
        good = os.path.join(tmp, "good.json")
        a = run([hlslc, "reflect", binary])
        b = run([hlslc, "reflect", binary, "-o", good])
        with open(good, encoding="utf-8") as f:
            same = b.returncode == 0 and b.stdout == "" and f.read() == a.stdout
        print("ok  " if same else "FAIL", "-o writes the JSON stdout shows")
        failures += 0 if same else 1
    return failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("--update", action="store_true")
    a = ap.parse_args()
    failures = goldens(a.hlslc, a.update) + errors(a.hlslc)
    if failures:
        print(f"{failures} failure(s)")
        return 1
    print("all reflect tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

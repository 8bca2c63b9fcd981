#!/usr/bin/env python3
"""hlslc trade end to end: the table, --json keys, --plot/--heatmaps files (all or none), the scene's [[variants]]
errors (key and line), option errors, --sweep. Small images: CI runs this under ASan too."""
import argparse, json, pathlib, subprocess, sys, tempfile

SHADER = "float4 k;\nfloat4 main() : COLOR { return k * k; }\n"
BASE = 'quad = true\nsize = [8, 8]\n[ps]\nfile = "k.hlsl"\n\n[params]\nk = [0.1, 0.3, 0.7, 1]\n\n'
VARIANTS = '[[variants]]\nname = "full"\n\n[[variants]]\nname = "half"\nprecision = "fp16"\n'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    a = ap.parse_args()
    fails = []

    def check(name, ok, detail=""):
        if not ok:
            fails.append(f"FAIL {name}\n{detail}")

    with tempfile.TemporaryDirectory() as t:
        d = pathlib.Path(t)
        (d / "k.hlsl").write_text(SHADER)
        (d / "k.toml").write_text(BASE + VARIANTS)

        def run(*args):
            return subprocess.run([a.hlslc, "trade", *args], cwd=d, capture_output=True, text=True, timeout=120)

        p = run("k.toml", "--repeats", "2")
        check("table", p.returncode == 0 and "half" in p.stdout and "psnr_db" in p.stdout and " inf " in p.stdout, p.stdout + p.stderr)
        check("no progress bar when stderr is not a terminal", "renders" not in p.stderr, p.stderr)
        p = run("k.toml", "--json", "--repeats", "1")
        try:
            j = json.loads(p.stdout)
            keys = {"variant", "profiles", "slots", "vs_slots", "ps_slots", "texture_fetches", "frame_ms", "time_ratio",
                    "max_abs_error", "mean_abs_error", "psnr_db", "pixels_off"}
            check("json: a list of objects with the keys", isinstance(j, list) and len(j) == 2 and all(keys <= set(o) for o in j), p.stdout)
            check("json: identical image has psnr 'inf'", j[0]["psnr_db"] == "inf" and j[0]["max_abs_error"] == 0, p.stdout)
            check("json: fp16 has a finite psnr", isinstance(j[1]["psnr_db"], float) and j[1]["max_abs_error"] > 0, p.stdout)
        except (ValueError, KeyError, IndexError) as e:
            check("json parses", False, f"{e}: {p.stdout}")
        p = run("k.toml", "--plot", "out.svg", "--heatmaps", "hm", "--repeats", "1")
        check("plot and heatmaps written", p.returncode == 0 and (d / "out.svg").read_text().startswith("<svg")
              and (d / "hm" / "half.png").read_bytes()[:4] == b"\x89PNG", p.stderr)
        p = run("k.toml", "--variant", "half", "--repeats", "1")
        check("--variant keeps one", p.returncode == 0 and "half" in p.stdout and "full  " not in p.stdout, p.stdout)
        p = run("k.toml", "--precisions", "fp24,pp", "--repeats", "1", "--json")
        names = [o["variant"] for o in json.loads(p.stdout)] if p.returncode == 0 else []
        check("--precisions expands variants without one", names == ["full/fp24", "full/pp", "half"], str(names) + p.stderr)
        p = run("k.toml", "--sweep", "k=0.1..0.9", "--steps", "3", "--json")
        try:
            s = json.loads(p.stdout)
            check("sweep json", len(s["steps"]) == 3 and "fp16" in s["summary"] and s["steps"][0]["value"] == 0.1, p.stdout)
        except (ValueError, KeyError) as e:
            check("sweep json parses", False, f"{e}: {p.stdout}{p.stderr}")
        p = run("k.toml", "--sweep", "k=0.1..0.9", "--steps", "3", "--plot", "sweep.svg")
        check("sweep table and plot", p.returncode == 0 and "fp24" in p.stdout and (d / "sweep.svg").is_file(), p.stderr)

        # Failures write nothing.
        (d / "keep.svg").write_text("old")
        p = run("k.toml", "--variant", "nope", "--plot", "keep.svg")
        check("unknown variant", p.returncode == 1 and "no variant 'nope'" in p.stderr and (d / "keep.svg").read_text() == "old", p.stderr)
        p = run("k.toml", "--plot", "out.png")
        check("plot must be svg", p.returncode == 1 and ".svg" in p.stderr, p.stderr)
        p = run("k.toml", "--sweep", "world_scale=1..10", "--plot", "keep.svg")
        check("world_scale needs a mesh", p.returncode == 1 and "built-in mesh" in p.stderr and (d / "keep.svg").read_text() == "old", p.stderr)
        for args, has in [(["--repeats", "0"], "--repeats takes an integer"), (["--steps", "1", "--sweep", "k=1..2"], "--steps"),
                          (["--sweep", "k"], "NAME=LO..HI"), (["--precisions", "fp8"], "--precisions"), (["--bogus"], "unknown option"),
                          (["--size", "0x4"], "--size"), (["--plot"], "needs a value")]:
            p = run("k.toml", *args)
            check(f"option error {args}", p.returncode == 2 and has in p.stderr, p.stderr)
        p = run()
        check("no scene: usage", p.returncode == 2 and "usage" in p.stderr, p.stderr)
        p = run("--help")
        check("--help", p.returncode == 0 and "--sweep" in p.stdout, p.stdout)

        # Scene errors name the key and the line.
        cases = [
            ('[[variants]]\nname = "a"\nprecision = "fp8"\n', "(11): error: 'precision' must be one of"),
            ('[[variants]]\nname = "a"\nmath = "fast"\n', "(11): error: 'math' must be one of"),
            ('[[variants]]\nprecision = "fp16"\n', "(9): error: a [[variants]] table needs a 'name'"),
            ('[[variants]]\nname = "a"\n[[variants]]\nname = "a"\n', "(11): error: variant name 'a' is used twice"),
            ('[[variants]]\nname = "a"\ncolour = 1\n', "(11): error: unknown key 'colour' in [[variants]]"),
            ('[[variants]]\nname = "a"\n[variants.defines]\n"9x" = 1\n', "(12): error: define '9x' is not an identifier"),
            ('[[variants]]\nname = "a"\n[variants.defines]\nX = [1]\n', "(12): error: define 'X' must be"),
            ('[[variants]]\nname = "a"\n[variants.vs]\nfile = "k.hlsl"\n', "variant 'a' has a [vs] but no [ps]"),
            ('[[variants]]\nname = "a"\ntechnique = "T"\n[variants.ps]\nfile = "k.hlsl"\n', "names both an effect/technique and"),
            ('[[variants]]\nname = "a"\n[variants.ps]\nentry = "main"\n', "[variants.ps] needs 'file'"),
            ('[[variants]]\nname = "a"\nprecision = "fp16"\n', None),
        ]
        for text, has in cases:
            (d / "bad.toml").write_text(BASE + text)
            p = subprocess.run([a.hlslc, "trade", "bad.toml", "--repeats", "1"], cwd=d, capture_output=True, text=True, timeout=60)
            if has is None:
                check("valid variant", p.returncode == 0, p.stderr)
            else:
                check(f"scene error {has}", p.returncode == 1 and has in p.stderr, p.stderr)
        (d / "arr.toml").write_text('variants = 3\n' + BASE)
        p = run("arr.toml")
        check("variants not an array", p.returncode == 1 and "arr.toml(1): error: 'variants' must be an array of tables" in p.stderr, p.stderr)
        (d / "ref.toml").write_text('reference = "zz"\n' + BASE + VARIANTS)
        p = run("ref.toml")
        check("reference names no variant", p.returncode == 1 and "ref.toml(1): error: 'reference' names no variant" in p.stderr, p.stderr)
        (d / "lut.toml").write_text(BASE + '[textures.T]\nprocedural = "checker"\nexponent = 4\n')
        p = run("lut.toml")
        check("exponent only for pow_lut", p.returncode == 1 and "lut.toml(11): error: 'exponent' is a key of" in p.stderr, p.stderr)
        (d / "lut2.toml").write_text(BASE + '[textures.T]\nprocedural = "pow_lut"\nexponent = -1\n')
        p = run("lut2.toml")
        check("exponent range", p.returncode == 1 and "'exponent' must be a number from 0 to 4096" in p.stderr, p.stderr)

    for f in fails:
        print(f)
    print(f"trade: {len(fails)} failures")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Smoke test of the peer benchmark (tests/bench/llvmpipe_peer.cpp; ctest 'peer', built only with OSMesa).

Not a timing: one frame at 128x128 of samples/bench/phong1024.toml, then checks
- the JSON line's shape (both renderers' frame_ms, fragments, ns_per_fragment, threads; ratio; the options);
- the fragment counts against the sphere's projected disc, computed here: a unit sphere seen from 2.6 has the
  angular radius asin(1/2.6); its silhouette is a circle of radius tan(asin(1/2.6)) / tan(fov/2) in normalised
  device coordinates, so pi * (r * 64)^2 = 10,275 pixels at 128x128 (the 100-segment mesh is a little smaller);
- the two images agree (tolerances below, with why), and both PNGs were written at the right size;
- bad input: an option without its value and a scene that is not the Phong effect fail with a message.
"""
import argparse
import json
import math
import pathlib
import struct
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", data[16:24])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    fails = []

    def check(cond, msg):
        if not cond:
            fails.append(msg)

    size = 128
    r = subprocess.run([a.bench, "--frames", "1", "--size", f"{size}x{size}", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        print(f"FAIL: exit {r.returncode}\n{r.stderr}")
        return 1
    lines = r.stdout.strip().splitlines()
    check(len(lines) == 1, f"one JSON line expected, got {len(lines)}")
    j = json.loads(lines[-1])
    for side in ("llvmpipe", "hlslc"):
        s = j.get(side, {})
        for key, kind in (("frame_ms", float), ("fragments", int), ("ns_per_fragment", float), ("threads", int)):
            check(isinstance(s.get(key), (int, float) if kind is float else int), f"{side}.{key} missing or not a {kind.__name__}")
        check(s.get("frame_ms", 0) > 0, f"{side}.frame_ms must be positive")
        check(s.get("threads") == 1, f"{side}.threads must be 1 (the default)")
    check(j["llvmpipe"].get("lp_num_threads") == 0, "--threads 1 must run llvmpipe with LP_NUM_THREADS=0")
    check("llvmpipe" in j["llvmpipe"].get("renderer", ""), "the GL renderer must be llvmpipe")
    check(j.get("ratio", 0) > 0, "ratio must be positive")
    want_ratio = j["hlslc"]["frame_ms"] / j["llvmpipe"]["frame_ms"]
    check(abs(j.get("ratio", 0) - want_ratio) <= 1e-9 * want_ratio, "ratio must be hlslc.frame_ms / llvmpipe.frame_ms")
    o = j.get("options", {})
    check(o.get("frames") == 1 and o.get("threads") == 1 and o.get("size") == f"{size}x{size}", f"options: {o}")

    # Fragments: the disc of the silhouette, within 2% (the tessellated sphere is inside the true one: a
    # 100-gon has 0.07% less area than its circle; the rest is the pixel grid on the edge). The two renderers
    # sample the same D3D9 pixel centres, so they cover the same pixels up to 0.5% of them: edge pixels where
    # llvmpipe's fixed-point vertex snapping (1/256 pixel) and the VM's float edge functions, or the two fill
    # rules for a centre exactly on an edge, disagree.
    radius = math.tan(math.asin(1 / 2.6)) / math.tan(math.radians(25)) * size / 2
    disc = math.pi * radius * radius
    gl, vm = j["llvmpipe"]["fragments"], j["hlslc"]["fragments"]
    for name, n in (("llvmpipe", gl), ("hlslc", vm)):
        check(abs(n - disc) <= 0.02 * disc, f"{name}: {n} fragments, the disc has {disc:.0f}")
    check(abs(gl - vm) <= 0.005 * disc, f"fragments differ: llvmpipe {gl}, hlslc {vm}")

    # Images (8-bit steps): where both drew, at most 2 apart. Both evaluate the same fp32 math; llvmpipe's
    # normalize and pow (exp2/log2 approximations) and its interpolation differ from the VM's rsq and squarings by
    # a few ulp, which moves a colour by less than one 8-bit step, so a value near a rounding boundary can land
    # one step away; 2 leaves room for both renderers' rounding at once. A wrong translation (a missed
    # normalisation, a flipped normal, light or cull) moves most pixels by tens of steps. Pixels only one side
    # drew are bounded as the fragment counts are, and the mean over the image stays below 0.5 step.
    img = j.get("image", {})
    check(img.get("pixels") == size * size, f"image.pixels: {img.get('pixels')}")
    check(img.get("max_abs_diff_covered", 99) <= 2, f"image.max_abs_diff_covered {img.get('max_abs_diff_covered')} > 2")
    check(img.get("coverage_differing", 1e9) <= 0.005 * disc, f"image.coverage_differing {img.get('coverage_differing')}")
    check(img.get("mean_abs_diff", 99) < 0.5, f"image.mean_abs_diff {img.get('mean_abs_diff')} >= 0.5")
    for name in ("llvmpipe.png", "hlslc.png"):
        p = out / name
        check(p.is_file() and png_size(p) == (size, size), f"{p}: missing or not {size}x{size}")

    # Bad input: a clear message and a failing exit code, no crash.
    r = subprocess.run([a.bench, "--frames"], capture_output=True, text=True, timeout=60)
    check(r.returncode == 2 and "--frames needs a value" in r.stderr, f"--frames without a value: {r.returncode} {r.stderr!r}")
    r = subprocess.run([a.bench, str(ROOT / "samples/diffuse.toml"), "--frames", "1", "--size", "16x16"],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 1 and "renders the Phong effect" in r.stderr, f"a non-Phong scene: {r.returncode} {r.stderr!r}")

    for f in fails:
        print("FAIL:", f)
    if not fails:
        print(f"peer smoke test passed: {gl} / {vm} fragments (disc {disc:.0f}), image {img}")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())

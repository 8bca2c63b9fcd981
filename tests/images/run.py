#!/usr/bin/env python3
"""Golden images: every samples/*.toml scene renders (256x256) to samples/<scene>.expected.png, within a
tolerance: each channel may differ by at most 2/255, and at most 0.1% of the pixels may differ at all.
On a mismatch the actual image and a diff image (differing pixels in white) are written to the output folder.

  run.py --hlslc build/bin/hlslc [--update] [--out DIR]
"""
import argparse, os, pathlib, struct, subprocess, sys, tempfile, zlib

ROOT = pathlib.Path(__file__).resolve().parents[2]

def read_png(path):
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, w, h, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), f"{path}: only 8-bit RGB/RGBA"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = 3 if ctype == 2 else 4
    raw, stride = zlib.decompress(idat), w * bpp
    out, prev = bytearray(), bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out += line
        prev = line
    return w, h, bpp, bytes(out)

def write_ppm(path, w, h, rgb):
    pathlib.Path(path).write_bytes(f"P6\n{w} {h}\n255\n".encode() + bytes(rgb))

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("--update", action="store_true")
    ap.add_argument("--out", default=None)
    ap.add_argument("--no-memory-check", action="store_true", help="sanitizer builds: their shadow memory is not the renderer's")
    a = ap.parse_args()
    out = pathlib.Path(a.out or tempfile.mkdtemp(prefix="hlslc-images-"))
    out.mkdir(parents=True, exist_ok=True)
    passed, failures = 0, []
    for scene in sorted((ROOT / "samples").glob("*.toml")):
        actual = out / (scene.stem + ".png")
        golden = scene.with_suffix(".expected.png")
        p = subprocess.run([a.hlslc, "render", str(scene), "-o", str(actual), "--size", "256x256"],
                           capture_output=True, text=True, env=dict(os.environ, NO_COLOR="1"))
        if p.returncode != 0:
            failures.append(f"{scene.name}: render failed\n{p.stderr}")
            continue
        if a.update:
            golden.write_bytes(actual.read_bytes())
            passed += 1
            continue
        if not golden.exists():
            failures.append(f"{scene.name}: no golden image {golden.name} (run with --update)")
            continue
        w1, h1, b1, d1 = read_png(golden)
        w2, h2, b2, d2 = read_png(actual)
        if (w1, h1) != (w2, h2):
            failures.append(f"{scene.name}: size {w2}x{h2}, golden {w1}x{h1}")
            continue
        bad, worst, diff = 0, 0, bytearray(w1 * h1 * 3)
        for i in range(w1 * h1):
            d = max(abs(d1[i * b1 + c] - d2[i * b2 + c]) for c in range(3))
            worst = max(worst, d)
            if d:
                bad += 1
                diff[i * 3:i * 3 + 3] = b"\xff\xff\xff" if d > 2 else b"\x80\x80\x80"
        if worst > 2 or bad > w1 * h1 // 1000:
            write_ppm(out / (scene.stem + ".diff.ppm"), w1, h1, diff)
            failures.append(f"{scene.name}: {bad} pixels differ (max {worst}/255); actual {actual}, diff {out / (scene.stem + '.diff.ppm')}")
        else:
            passed += 1
    # The reference workload (shared/reference/performance-anchors.md): 1024x1024 Phong under 100 MB.
    import resource
    if a.no_memory_check:
        for f in failures:
            print("FAIL:", f)
        print(f"{passed} passed, {len(failures)} failed")
        return 1 if failures else 0
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    big = out / "phong1024.png"
    p = subprocess.run([a.hlslc, "render", str(ROOT / "samples/phong.toml"), "--size", "1024x1024", "-o", str(big), "--stats"],
                       capture_output=True, text=True)
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    stats = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else ""
    if p.returncode != 0 or peak_mb >= 100 or before / 1024 >= 100:
        failures.append(f"1024x1024 Phong: rc={p.returncode}, peak {peak_mb:.1f} MB (limit 100) {p.stderr}")
    else:
        passed += 1
        print(f"1024x1024 Phong: peak {peak_mb:.1f} MB, {stats}")
    for f in failures:
        print("FAIL:", f)
    print(f"{passed} passed, {len(failures)} failed")
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The installed CMake package: `cmake --install` to a temporary prefix, then a consumer project
(tests/package/consumer) that uses find_package(hlslc) and hlslc_add_shaders builds with Ninja and runs; an
edit of a nested include rebuilds exactly the shaders that include it, and a build without changes does nothing.

  run.py --build <hlslc build dir> --cmake <cmake> --ninja <ninja> [--cxx <compiler>]
"""
import argparse, os, pathlib, shutil, subprocess, sys, tempfile, time

HERE = pathlib.Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--cmake", default="cmake")
    ap.add_argument("--ninja", default="ninja")
    ap.add_argument("--cxx", default="")
    args = ap.parse_args()
    failures = []
    count = 0

    def check(name, cond, detail=""):
        nonlocal count
        count += 1
        if not cond:
            failures.append(f"{name}: {detail}")
        return cond

    def run(cmd, cwd=None):
        p = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True, timeout=300)
        return p.returncode, p.stdout + p.stderr

    ninja = shutil.which(args.ninja) or args.ninja
    with tempfile.TemporaryDirectory() as d:
        tmp = pathlib.Path(d)
        prefix = tmp / "prefix"
        rc, out = run([args.cmake, "--install", args.build, "--prefix", prefix])
        check("install", rc == 0, out)
        installed = sorted(str(p.relative_to(prefix)) for p in prefix.rglob("*") if p.is_file())
        need = ["bin/hlslc", "lib/cmake/hlslc/HlslcShaders.cmake", "lib/cmake/hlslc/hlslcConfig.cmake",
                "lib/cmake/hlslc/hlslcConfigVersion.cmake"]
        check("installed files", all(f in installed for f in need), str(installed))
        # The executable and the CMake files: no libraries, no headers (and so no staged-header symlinks).
        check("nothing else of the build", not any(f.endswith((".a", ".so", ".h", ".hpp")) for f in installed)
              and not any(p.is_symlink() for p in prefix.rglob("*")), str(installed))
        # The consumer is copied, so that touching its include changes nothing in the repository.
        src = tmp / "consumer"
        shutil.copytree(HERE / "consumer", src)
        build = tmp / "build"
        cfg = [args.cmake, "-S", src, "-B", build, "-G", "Ninja", f"-DCMAKE_MAKE_PROGRAM={ninja}",
               f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"]
        if args.cxx:
            cfg.append(f"-DCMAKE_CXX_COMPILER={args.cxx}")
        rc, out = run(cfg)
        if not check("configure the consumer", rc == 0, out):
            return report(failures, count)
        rc, out = run([ninja, "-C", build])
        check("build the consumer", rc == 0, out)
        check("the shaders were compiled", "hlslc hlslc/consumer/tint.h (ps_2_0 main)" in out
              and "hlslc hlslc/consumer/plain.h (vs_2_0 VS)" in out
              and "hlslc hlslc/consumer/tint_ps30.cso (ps_3_0 main)" in out, out)
        rc, out = run([build / "consumer"])
        check("the consumer runs", rc == 0 and out.startswith("tint.h: FFFF0200") and "plain.h: FFFE0200" in out
              and "tint_ps30.cso: FFFF0300" in out and out.rstrip().endswith(": ok"), out)
        depfile = build / "hlslc/consumer/tint.h.d"
        text = depfile.read_text() if depfile.exists() else ""
        check("depfile lists the nested include", "a.fxh" in text and "sub/b.fxh" in text, text)

        def planned():
            rc, out = run([ninja, "-C", build, "-n"])
            return rc, out

        rc, out = planned()
        check("nothing to do after a build", rc == 0 and "ninja: no work to do." in out, out)
        # Touch the nested include: the two tint shaders rerun, plain does not.
        time.sleep(0.05)  # file times come from a coarse clock: be sure the edit is newer than the outputs
        os.utime(src / "shaders/sub/b.fxh")
        rc, out = planned()
        steps = [l.split("] ", 1)[1] for l in out.splitlines() if l.startswith("[") and "] " in l]
        shaders = sorted(s for s in steps if s.startswith("hlslc "))
        check("an include edit reruns exactly its shaders", shaders == [
            "hlslc hlslc/consumer/tint.h (ps_2_0 main)", "hlslc hlslc/consumer/tint_ps30.cso (ps_3_0 main)"], str(steps))
        rc, out = run([ninja, "-C", build])
        check("rebuild", rc == 0, out)
        rc, out = planned()
        check("nothing to do after the rebuild", rc == 0 and "ninja: no work to do." in out, out)
        # Editing the plain shader reruns only it.
        time.sleep(0.05)
        (src / "shaders/plain.hlsl").write_text((src / "shaders/plain.hlsl").read_text() + "// edited\n")
        rc, out = planned()
        steps = [l.split("] ", 1)[1] for l in out.splitlines() if l.startswith("[") and "] " in l]
        check("a source edit reruns its shader", [s for s in steps if s.startswith("hlslc ")] ==
              ["hlslc hlslc/consumer/plain.h (vs_2_0 VS)"], str(steps))
        # A shader error fails the build with the located diagnostic and leaves the old header alone.
        before = (build / "hlslc/consumer/plain.h").read_text()
        (src / "shaders/plain.hlsl").write_text("float4 VS(float4 p : POSITION) : POSITION { return q; }\n")
        rc, out = run([ninja, "-C", build])
        check("a shader error fails the build", rc != 0 and "plain.hlsl(1,52): error X3004" in out, out)
        check("the old header stays", (build / "hlslc/consumer/plain.h").read_text() == before)
        # Makefiles (CMake 3.20 and later read DEPFILE there too): an include edit reruns exactly its shaders.
        make = shutil.which("make")
        if make:
            shutil.rmtree(src)
            shutil.copytree(HERE / "consumer", src)
            mbuild = tmp / "make"
            cfg = [args.cmake, "-S", src, "-B", mbuild, "-G", "Unix Makefiles", f"-DCMAKE_PREFIX_PATH={prefix}",
                   f"-DCMAKE_MAKE_PROGRAM={make}"] + ([f"-DCMAKE_CXX_COMPILER={args.cxx}"] if args.cxx else [])
            rc, out = run(cfg)
            rc2, out2 = run([make, "-C", mbuild]) if rc == 0 else (rc, "")
            check("Makefiles: build", rc == 0 and rc2 == 0 and run([mbuild / "consumer"])[0] == 0, out + out2)
            time.sleep(0.05)
            os.utime(src / "shaders/sub/b.fxh")
            rc, out = run([make, "-C", mbuild])
            steps = sorted(l.split("] ", 1)[1] for l in out.splitlines() if "] hlslc " in l)
            check("Makefiles: an include edit reruns exactly its shaders", rc == 0 and steps == [
                "hlslc hlslc/consumer/tint.h (ps_2_0 main)", "hlslc hlslc/consumer/tint_ps30.cso (ps_3_0 main)"], out)
            rc, out = run([make, "-C", mbuild])
            check("Makefiles: nothing to do", rc == 0 and "] hlslc " not in out and "Building" not in out, out)
    return report(failures, count)


def report(failures, count):
    for f in failures:
        print("FAIL:", f)
    print(f"{count - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Runs tests/serve/browser_test.js: installs puppeteer-core with `npm ci` from package-lock.json into the work
folder (once; again when the lock file changes), then drives the page in Debian's headless Chromium.
Exits 77 (ctest: skipped) when chromium, node or npm is missing; CI installs them (scripts/test.sh).

  run_browser.py --hlslc build/bin/hlslc --work build/tests/serve_browser [--screenshot docs/img/playground.png]
"""
import argparse, os, pathlib, shutil, subprocess, sys

HERE = pathlib.Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--screenshot")
    args = ap.parse_args()
    chromium = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    node, npm = shutil.which("node"), shutil.which("npm")
    missing = [n for n, p in (("chromium", chromium), ("node", node), ("npm", npm)) if not p]
    if missing:
        print(f"SKIP: {', '.join(missing)} not installed (apt-get install chromium nodejs npm)")
        return 77
    work = pathlib.Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    lock = (HERE / "package-lock.json").read_bytes()
    stamp = work / "node_modules" / ".hlslc-lock"
    if not stamp.exists() or stamp.read_bytes() != lock:
        for name in ("package.json", "package-lock.json"):
            shutil.copyfile(HERE / name, work / name)
        r = subprocess.run([npm, "ci", "--no-audit", "--no-fund", "--loglevel=error"], cwd=work)
        if r.returncode != 0:
            print("npm ci failed (the npm registry is needed once to install puppeteer-core)")
            return 1
        stamp.write_bytes(lock)
    env = dict(os.environ, NODE_PATH=str(work / "node_modules"))
    cmd = [node, str(HERE / "browser_test.js"), "--hlslc", os.path.abspath(args.hlslc), "--chromium", chromium]
    if args.screenshot:
        cmd += ["--screenshot", os.path.abspath(args.screenshot)]
    return subprocess.run(cmd, env=env, timeout=240).returncode


if __name__ == "__main__":
    sys.exit(main())

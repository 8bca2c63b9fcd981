#!/usr/bin/env python3
"""hlslc in a user's build: SARIF diagnostics, -MD/-MF depfiles, `hlslc batch` and its progress line.

  build_integration.py --hlslc build/bin/hlslc

The expected values are computed here from the sources this script writes (columns from str.index, the
depfile from the include tree, batch outputs from one hlslc process per job).
"""
import argparse, json, os, re, pathlib, pty, select, shutil, subprocess, sys, tempfile

TINT = """float4 tint;
float4 main(float2 uv : TEXCOORD0) : COLOR { return tint * uv.x * SCALE; }
"""
# Two X3206 warnings (lines 1 and 3) and one X3004 error (line 4).
MIXED = """float3 f(float4 v) { float3 r = v; return r; }
float4 main(float4 c : COLOR0) : COLOR {
  float2 t = c;
  return float4(f(c), t.x) + undeclared;
}
"""


def run(hlslc, args, cwd, stderr_tty=False):
    env = dict(os.environ, NO_COLOR="1")
    if not stderr_tty:
        p = subprocess.run([hlslc] + args, cwd=cwd, capture_output=True, env=env, timeout=120)
        return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace"), p.stderr
    # stderr on a pseudo-terminal (as in an interactive shell), stdout a pipe.
    master, slave = pty.openpty()
    p = subprocess.Popen([hlslc] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=slave, env=env)
    os.close(slave)
    data = b""
    while True:
        r, _, _ = select.select([master], [], [], 60)
        if not r:
            break
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        data += chunk
    out = p.stdout.read()
    p.wait(timeout=60)
    os.close(master)
    return p.returncode, out.decode("utf-8", "replace"), data.decode("utf-8", "replace"), data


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
        return cond

    with tempfile.TemporaryDirectory() as d:
        tmp = pathlib.Path(d)
        (tmp / "mixed.hlsl").write_text(MIXED)
        (tmp / "tint.hlsl").write_text(TINT)

        # --- SARIF ---------------------------------------------------------------------------------------
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=sarif", "/Fe", "mixed.sarif", "mixed.hlsl"], tmp)
        check("sarif: failure status", r[0] == 1, r[2])
        log = None
        try:
            log = json.loads(r[3].decode("utf-8"))  # stderr is the log and nothing else
        except (ValueError, UnicodeDecodeError) as e:
            check("sarif parses", False, f"{e}: {r[2][:500]}")
        if log:
            fe = (tmp / "mixed.sarif").read_text() if (tmp / "mixed.sarif").exists() else ""
            check("sarif: /Fe has the same log", fe == r[2], fe[:200])
            check("sarif: top level", log.get("version") == "2.1.0"
                  and log.get("$schema", "").endswith("/sarif-schema-2.1.0.json")
                  and len(log.get("runs", [])) == 1, str(log)[:300])
            run0 = log["runs"][0]
            drv = run0["tool"]["driver"]
            check("sarif: driver", drv["name"] == "hlslc" and drv["version"] == "0.1.0", str(drv))
            rules = drv["rules"]
            check("sarif: rules are the codes that occur", sorted(x["id"] for x in rules) == ["X3004", "X3206"]
                  and all(x["shortDescription"]["text"] for x in rules), str(rules))
            results = run0["results"]
            # The located diagnostics, independently: the JSON form of the same compile.
            jr = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=json", "mixed.hlsl"], tmp)
            diags = json.loads(jr[2])
            check("json: keys", all(list(x.keys()) == ["file", "line", "column", "endColumn", "severity", "code",
                                                       "message"] for x in diags), jr[2])
            check("sarif: one result per diagnostic", len(results) == len(diags) == 3, f"{results} {diags}")
            for res, dg in zip(results, diags):
                loc = res["locations"][0]["physicalLocation"]
                reg = loc["region"]
                ok = (res["ruleId"] == dg["code"] and rules[res["ruleIndex"]]["id"] == res["ruleId"]
                      and res["level"] == dg["severity"] and res["message"]["text"] == dg["message"]
                      and loc["artifactLocation"]["uri"] == "mixed.hlsl"
                      and loc["artifactLocation"]["uriBaseId"] == "%SRCROOT%"
                      and run0["artifacts"][loc["artifactLocation"]["index"]]["location"]["uri"] == "mixed.hlsl"
                      and reg["startLine"] == dg["line"] and reg["startColumn"] == dg["column"]
                      and reg["endColumn"] == dg["endColumn"] + 1)
                check("sarif result matches the diagnostic", ok, f"{res} vs {dg}")
            # The X3004 region is exactly the identifier (columns from the source text; endColumn exclusive).
            line4 = MIXED.splitlines()[3]
            col = line4.index("undeclared") + 1
            err = [x for x in results if x["ruleId"] == "X3004"]
            check("sarif: X3004 region", len(err) == 1 and err[0]["level"] == "error" and
                  err[0]["locations"][0]["physicalLocation"]["region"] == {"startLine": 4, "startColumn": col,
                                                                            "endColumn": col + len("undeclared")},
                  str(err))
            warn = [x for x in results if x["ruleId"] == "X3206"]
            check("sarif: X3206 warnings", [x["level"] for x in warn] == ["warning", "warning"] and
                  sorted(x["locations"][0]["physicalLocation"]["region"]["startLine"] for x in warn) == [1, 3], str(warn))
            base = run0.get("originalUriBaseIds", {}).get("%SRCROOT%", {}).get("uri", "")
            check("sarif: %SRCROOT% is the working directory", base.startswith("file:///") and base.endswith("/")
                  and base.rstrip("/").endswith(tmp.name), base)
        # A clean compile: an empty result list; an absolute path with a space is a percent-encoded file URI.
        (tmp / "my shader.hlsl").write_text(MIXED.replace("+ undeclared", ""))
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=sarif", "/Fo", "w.cso", str(tmp / "my shader.hlsl")], tmp)
        try:
            log = json.loads(r[2])
            uri = log["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            check("sarif: warnings only", r[0] == 0 and len(log["runs"][0]["results"]) == 2, r[2])
            check("sarif: file URI", uri == "file://" + str(tmp).replace(" ", "%20") + "/my%20shader.hlsl", uri)
        except (ValueError, KeyError, IndexError) as e:
            check("sarif: warnings only", False, f"{e} {r[2][:300]}")
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=sarif", "/Fo", "t.cso", "/D", "SCALE=2", "tint.hlsl"], tmp)
        try:
            log = json.loads(r[2])
            check("sarif: no diagnostics", r[0] == 0 and log["runs"][0]["results"] == [] and
                  log["runs"][0]["tool"]["driver"]["rules"] == [], r[2])
        except ValueError as e:
            check("sarif: no diagnostics", False, f"{e} {r[2]}")
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=sarif", "nope.hlsl"], tmp)
        try:
            res = json.loads(r[2])["runs"][0]["results"]
            check("sarif: missing input", r[0] == 1 and len(res) == 1 and res[0]["ruleId"] == "X1507"
                  and "nope.hlsl" in res[0]["message"]["text"] and res[0]["locations"] == [], r[2])
        except (ValueError, KeyError) as e:
            check("sarif: missing input", False, f"{e} {r[2]}")
        # Invalid UTF-8 and control bytes: still valid JSON (U+FFFD).
        (tmp / "junk.hlsl").write_bytes(b"float4 main() : COLOR { return \xff\xfe\x01; }\n\xc0\x80 x")
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=sarif", "junk.hlsl"], tmp)
        try:
            log = json.loads(r[3].decode("utf-8"))
            texts = [x["message"]["text"] for x in log["runs"][0]["results"]]
            check("sarif: invalid UTF-8", r[0] == 1 and "syntax error: unexpected character '\ufffd'" in texts
                  and "syntax error: unexpected character '\\x01'" in texts, str(texts))
        except (ValueError, UnicodeDecodeError) as e:
            check("sarif: invalid UTF-8", False, f"{e} {r[3][:300]!r}")
        # Option warnings are X9005 diagnostics in the machine-readable forms, text lines otherwise.
        r = run(hlslc, ["/T", "ps_2_0", "/D", "SCALE=1", "/Zi", "/Vd", "--diagnostics-format=json", "tint.hlsl"], tmp)
        try:
            diags = json.loads(r[2])
            check("json: X9005 option warnings", r[0] == 0 and [(x["code"], x["severity"], x["line"]) for x in diags] ==
                  [("X9005", "warning", 0)] * 2 and "'/Zi'" in diags[0]["message"] and "'/Vd'" in diags[1]["message"], r[2])
        except ValueError as e:
            check("json: X9005 option warnings", False, f"{e} {r[2]}")
        r = run(hlslc, ["/T", "ps_2_0", "/D", "SCALE=1", "/Zi", "--diagnostics-format=sarif", "tint.hlsl"], tmp)
        try:
            run0 = json.loads(r[2])["runs"][0]
            check("sarif: X9005", r[0] == 0 and [x["id"] for x in run0["tool"]["driver"]["rules"]] == ["X9005"] and
                  run0["results"][0]["locations"] == [] and run0["results"][0]["level"] == "warning", r[2])
        except (ValueError, KeyError, IndexError) as e:
            check("sarif: X9005", False, f"{e} {r[2]}")
        r = run(hlslc, ["/T", "ps_2_0", "/D", "SCALE=1", "/Zi", "tint.hlsl"], tmp)
        check("fxc form: option warning text", r[0] == 0 and r[2].startswith("hlslc: warning: option '/Zi' has no effect")
              and "X9005" not in r[2], r[2])
        r = run(hlslc, ["/T", "ps_2_0", "--diagnostics-format=sarif2", "tint.hlsl"], tmp)
        check("unknown diagnostics format", r[0] == 2 and "unknown diagnostics format 'sarif2'" in r[2], r[2])

        # --- depfiles ------------------------------------------------------------------------------------
        dep = tmp / "dep"
        (dep / "sub").mkdir(parents=True)
        (dep / "inc").mkdir()
        (dep / "odd dir").mkdir()
        (dep / "out").mkdir()
        (dep / "main.hlsl").write_text('#include "a.fxh"\n#include "c.fxh"\n#include "odd dir/d$1#.fxh"\n'
                                       '#if 0\n#include "never.fxh"\n#endif\n#include "a.fxh"\n'
                                       'float4 main(float2 uv : TEXCOORD0) : COLOR { return A * B * C * D * uv.x; }\n')
        (dep / "a.fxh").write_text('#ifndef A_FXH\n#define A_FXH\n#include "sub/b.fxh"\nfloat4 A;\n#endif\n')
        (dep / "sub/b.fxh").write_text("float4 B;\n")
        (dep / "inc/c.fxh").write_text("float4 C;\n")
        (dep / "odd dir/d$1#.fxh").write_text("float4 D;\n")
        r = run(hlslc, ["/T", "ps_2_0", "/I", "inc", "-MD", "/Fo", "out/main.cso", "/Fh", "out/main.h", "main.hlsl"], dep)
        expected = ("out/main.cso: \\\n  main.hlsl \\\n  a.fxh \\\n  sub/b.fxh \\\n  inc/c.fxh \\\n"
                    "  odd\\ dir/d$$1\\#.fxh\n")
        got = (dep / "out/main.cso.d").read_text() if (dep / "out/main.cso.d").exists() else "(none)"
        check("-MD: depfile next to the object", r[0] == 0 and got == expected, r[2] + got)
        r = run(hlslc, ["/T", "ps_2_0", "/I", "inc", "-MD", "-MF", "out/h.d", "/Fh", "out/only.h", "main.hlsl"], dep)
        got = (dep / "out/h.d").read_text() if (dep / "out/h.d").exists() else "(none)"
        check("-MF names the depfile; the target is the header", r[0] == 0 and
              got == expected.replace("out/main.cso:", "out/only.h:"), r[2] + got)
        r = run(hlslc, ["/T", "ps_2_0", "/I", "inc", "-MD", "-MFout/glued.d", "/Fc", "out/l.asm", "main.hlsl"], dep)
        got = (dep / "out/glued.d").read_text() if (dep / "out/glued.d").exists() else "(none)"
        check("-MF glued; the target is the listing", r[0] == 0 and got.startswith("out/l.asm: \\\n  main.hlsl"), got)
        r = run(hlslc, ["/I", "inc", "-MD", "/P", "out/main.pp", "main.hlsl"], dep)
        got = (dep / "out/main.pp.d").read_text() if (dep / "out/main.pp.d").exists() else "(none)"
        check("-MD with /P", r[0] == 0 and got == expected.replace("out/main.cso:", "out/main.pp:"), r[2] + got)
        # On failure no depfile is written and an old one is left alone.
        (dep / "bad.hlsl").write_text('#include "a.fxh"\nfloat4 main() : COLOR { return nothing; }\n')
        (dep / "out/bad.cso.d").write_text("old\n")
        r = run(hlslc, ["/T", "ps_2_0", "-MD", "/Fo", "out/bad.cso", "bad.hlsl"], dep)
        check("-MD on failure", r[0] == 1 and (dep / "out/bad.cso.d").read_text() == "old\n"
              and not (dep / "out/bad.cso").exists(), r[2])
        (dep / "out/twice.cso").write_bytes(b"old")
        for extra, names in ((["-MD", "-MF", "out/twice.cso"], "(/Fo and -MF)"), (["/Fc", "out/./twice.cso"], "(/Fo and /Fc)")):
            r = run(hlslc, ["/T", "ps_2_0", "/I", "inc", "/Fo", "out/twice.cso"] + extra + ["main.hlsl"], dep)
            check(f"one file named by two outputs {names}", r[0] == 2 and f"'out/twice.cso' is named by two outputs {names}"
                  in r[2] and (dep / "out/twice.cso").read_bytes() == b"old", r[2])
        r = run(hlslc, ["/T", "ps_2_0", "-MD", "main.hlsl", "/I", "inc"], dep)
        check("-MD without an output", r[0] == 2 and "-MD needs an output file" in r[2], r[2])
        r = run(hlslc, ["/T", "ps_2_0", "-MF", "x.d", "/I", "inc", "/Fo", "out/x.cso", "main.hlsl"], dep)
        check("-MF without -MD warns", r[0] == 0 and "'-MF' has no effect without -MD" in r[2]
              and not (dep / "x.d").exists(), r[2])

        # --- batch ---------------------------------------------------------------------------------------
        b = tmp / "b"
        (b / "shaders").mkdir(parents=True)
        (b / "out").mkdir()
        (b / "shaders/tint.hlsl").write_text(TINT)
        (b / "shaders/mixed.hlsl").write_text(MIXED.replace("+ undeclared", ""))
        lines = ["# permutations of tint.hlsl", ""]
        jobs = []
        for i, (prof, scale) in enumerate([(p, s) for p in ("ps_2_0", "ps_2_a", "ps_3_0") for s in (1, 2, 3, 4)]):
            jobs.append(["/T", prof, "/D", f"SCALE={scale}", "/Fo", f"out/tint_{i}.cso", "/Fc", f"out/tint_{i}.asm",
                         "shaders/tint.hlsl"])
        jobs.insert(3, ["/T", "ps_2_0", "/Fh", "out/mixed.h", "/Vn", "g_mixed", "shaders/mixed.hlsl"])  # warnings
        jobs.insert(7, ["/T", "ps_2_0", "/D", "SCALE=nothing", "shaders/tint.hlsl"])  # fails: X3004
        jobs.append(["/T", "ps_2_0", "/D", "SCALE=5", "/Fo", "out/with space.cso", "shaders/tint.hlsl"])
        def job_line(j):  # some quoted words
            return " ".join(f'"{a}"' if a.startswith("SCALE=2") else f"'{a}'" if " " in a else a for a in j)
        lines += [job_line(j) for j in jobs]
        lines.insert(5, "   ")
        (b / "jobs.txt").write_text("\n".join(lines) + "\n")
        # Reference: one hlslc process per job, in the job file's directory.
        ref_err, ref_out = [], ""
        for j in jobs:
            rr = run(hlslc, j, b)
            ref_err.append(rr[2])
            ref_out += rr[1]
        ref_files = {p.name: p.read_bytes() for p in (b / "out").iterdir()}
        check("batch reference outputs", len(ref_files) == 12 * 2 + 2 and "with space.cso" in ref_files, str(sorted(ref_files)))
        jobline = {}
        n = 0
        for k, l in enumerate(lines):
            if l.strip() and not l.strip().startswith("#"):
                jobline[n] = k + 1
                n += 1
        expected_err = ""
        for k, e in enumerate(ref_err):
            if e:
                # The batch names files as it resolved them: relative to the job file's directory, b/.
                expected_err += (f"b/jobs.txt:{jobline[k]}: {lines[jobline[k] - 1].strip()}\n" +
                                 e.replace("shaders/", "b/shaders/"))
        outputs = {}
        for jn in ("1", "4"):
            shutil.rmtree(b / "out")
            (b / "out").mkdir()
            r = run(hlslc, ["batch", "b/jobs.txt", "-j", jn, "--keep-going"], tmp)
            outputs[jn] = (r, {p.name: p.read_bytes() for p in (b / "out").iterdir()})
            summary = f"hlslc batch: {len(jobs)} jobs: {len(jobs) - 1} succeeded, 1 failed\n"
            check(f"batch -j{jn}: status and summary", r[0] == 1 and r[2].endswith(summary), r[2][-300:])
            check(f"batch -j{jn}: diagnostics in job order, as hlslc prints them", r[2] == expected_err + summary,
                  f"got:\n{r[2]}\nexpected:\n{expected_err + summary}")
            check(f"batch -j{jn}: stdout", r[1] == ref_out, r[1][:300])
            check(f"batch -j{jn}: outputs equal one hlslc per job", outputs[jn][1] == ref_files,
                  str(sorted(set(outputs[jn][1]) ^ set(ref_files))))
            check(f"batch -j{jn}: no progress line in a pipe", "\r" not in r[2] and "\x1b" not in r[2], repr(r[2][:200]))
        check("batch: -j1 and -j4 identical", outputs["1"][0][1:3] == outputs["4"][0][1:3] and
              outputs["1"][1] == outputs["4"][1])
        # Without --keep-going no job starts after a failure (-j1: exactly the jobs before it and itself).
        shutil.rmtree(b / "out")
        (b / "out").mkdir()
        r = run(hlslc, ["batch", "-j1", "b/jobs.txt"], tmp)
        ran = len([p for p in (b / "out").iterdir() if p.suffix == ".cso"])  # jobs 0-2 and 4-6 write a .cso
        check("batch: stops after a failure", r[0] == 1 and ran == 6 and
              f"{len(jobs)} jobs: 7 succeeded, 1 failed, {len(jobs) - 8} not run (a job failed; --keep-going runs "
              "them all)" in r[2], r[2][-300:])
        # All good: status 0.
        (b / "ok.txt").write_text("".join(job_line(j) + "\n" for j in jobs if "SCALE=nothing" not in j))
        r = run(hlslc, ["batch", "b/ok.txt"], tmp)
        check("batch: all succeed", r[0] == 0 and r[2].endswith(f"{len(jobs) - 1} jobs: {len(jobs) - 1} succeeded, 0 failed\n"),
              r[2][-300:])
        # Progress on a terminal: a \r-updated [n/N] line, erased at the end (the summary starts a clean line).
        many = "".join(f"hlslc /T ps_2_0 /D SCALE={i} /Fo out/p{i}.cso shaders/tint.hlsl\n" for i in range(20))
        (b / "many.txt").write_text(many)
        r = run(hlslc, ["batch", "-j1", "b/many.txt"], tmp, stderr_tty=True)
        check("batch: progress on a terminal", r[0] == 0 and re.search(
              r"\r\[\d+/20\] hlslc /T ps_2_0 /D SCALE=\d+ /Fo out/p\d+\.cso shaders/tint\.hlsl\x1b\[K", r[2])
              and "\r\x1b[Khlslc batch: 20 jobs: 20 succeeded, 0 failed" in r[2], repr(r[2][:300]))
        # Bad job files: errors name the file and line; nothing runs.
        (b / "bad.txt").write_text('/T ps_2_0 shaders/tint.hlsl\n\n/T ps_2_0 "/D SCALE=1 shaders/tint.hlsl\n'
                                   'render x.toml -o x.png\n')
        r = run(hlslc, ["batch", "b/bad.txt"], tmp)
        check("batch: bad job file", r[0] == 2 and "b/bad.txt:3: error: unterminated quote" in r[2]
              and "b/bad.txt:4: error: a job is a compile command line" in r[2] and "'render'" in r[2]
              and "succeeded" not in r[2], r[2])
        r = run(hlslc, ["batch", "b/none.txt"], tmp)
        check("batch: missing job file", r[0] == 2 and "cannot read the job file 'b/none.txt'" in r[2], r[2])
        for bad in (["-j", "0"], ["-j", "x"], ["--fast"]):
            r = run(hlslc, ["batch", "b/ok.txt"] + bad, tmp)
            check(f"batch {bad}", r[0] == 2 and "error" in r[2], r[2])
        r = run(hlslc, ["batch", "--help"], tmp)
        check("batch --help", r[0] == 0 and r[1].startswith("usage: hlslc batch"), r[1])
        # A command-line error inside a job fails that job with hlslc's message.
        (b / "opt.txt").write_text("/T ps_2_0 /Qfoo shaders/tint.hlsl\n")
        r = run(hlslc, ["batch", "b/opt.txt"], tmp)
        check("batch: bad option in a job", r[0] == 1 and
              "b/opt.txt:1: /T ps_2_0 /Qfoo shaders/tint.hlsl\nhlslc: error: unknown option '/Qfoo'" in r[2], r[2])

        # Two jobs writing one file at once: each write is whole (the last rename wins), no temporary is left.
        (b / "same.txt").write_text("".join(f"/T ps_2_0 /D SCALE={k % 2 + 1} /Fo out/same.cso shaders/tint.hlsl\n"
                                            for k in range(8)))
        refs = set()
        for k in (1, 2):
            run(hlslc, ["/T", "ps_2_0", "/D", f"SCALE={k}", "/Fo", "out/same.cso", "shaders/tint.hlsl"], b)
            refs.add((b / "out/same.cso").read_bytes())
        r = run(hlslc, ["batch", "-j4", "b/same.txt"], tmp)
        check("batch: concurrent writers of one file", r[0] == 0 and (b / "out/same.cso").read_bytes() in refs
              and len(refs) == 2 and not list((b / "out").glob("*hlslc-tmp*")), r[2])
        # Paths relative to the job file are normalised: b/../tint.hlsl is tint.hlsl.
        (b / "up.txt").write_text("/T ps_2_0 /D SCALE=nothing ../tint.hlsl\n")
        r = run(hlslc, ["batch", "b/up.txt"], tmp)
        check("batch: normalised paths", r[0] == 1 and
              "\ntint.hlsl(2,67-71): error X3004: undeclared identifier 'nothing'\n" in r[2], r[2])

    for f in failures:
        print("FAIL:", f)
    print(f"{count - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

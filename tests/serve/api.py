#!/usr/bin/env python3
"""The playground's JSON endpoints without a browser: starts `hlslc serve --port 0`, then checks the page assets,
compile (listing, slots, diagnostics, refused #include), fit, render (PNG, limits, parameters), trade, and the
error answers: bad JSON 400, oversize body 413, unknown path 404, GET on an endpoint 405, foreign Host 403.

  api.py --hlslc build/bin/hlslc [-v]
"""
import argparse, base64, http.client, json, pathlib, subprocess, sys, threading

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Written for these tests.
FLAT_PS = """float4 Tint < string UIName = "Tint"; string UIWidget = "color"; > = {0.25, 0.5, 1, 1};
float Gain < string UIWidget = "slider"; float UIMin = 0; float UIMax = 4; > = 1;
float4 main(float2 t : TEXCOORD0) : COLOR
{
    return Tint * Gain;
}
"""
CONTROLS_PS = """float Hidden < string UIWidget = "None"; > = 2;
float3 NoDefault;
int Count < string SasUiLabel = "How many"; int UIMax = 8; > = 3;
float Wide < string UIWidget = "slider"; > = 5;
static float Internal = 1;
float4x4 M;
float4 main() : COLOR { return float4(NoDefault * Count * Hidden * Wide * Internal, M[0][0]); }
"""
BROKEN_PS = """float4 main() : COLOR
{
    float4 c = 1
    return c;
}
"""


# A slow request within every limit: fitting four passes of a shader that inlines 2^14 calls (each function calls
# the next one down twice) compiles it at every pixel profile, about 11 s here (load 3), past a 1 s time limit.
# (Inlining past 2^18 instructions is X5608 now, as nested unrolling past that is X3511; both were the slow cases
# before.)
SLOW_FX = "\n".join(["float f0(float x) { return x * 0.999 + 0.001; }"] +
                     [f"float f{k}(float x) {{ return f{k - 1}(x) + f{k - 1}(x * 0.5); }}" for k in range(1, 15)] +
                     ["float4 PS(float2 uv : TEXCOORD0, uniform float k) : COLOR { return f14(uv.x * k); }",
                      "technique T { " + " ".join(f"pass P{i} {{ PixelShader = compile ps_3_0 PS({i + 1}); }}" for i in range(4)) + " }",
                      ""])


class Server:
    def __init__(self, hlslc, *extra):
        self.proc = subprocess.Popen([hlslc, "serve", "--port", "0", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        if "listening on http://127.0.0.1:" not in line:
            self.proc.kill()
            raise SystemExit(f"hlslc serve did not start: {line!r} {self.proc.stderr.read()}")
        self.port = int(line.rsplit(":", 1)[1].strip().strip("/"))

    def request(self, method, path, body=None, headers=None):
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
        data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
        c.request(method, path, body=data, headers=headers or {"Content-Type": "application/json"})
        r = c.getresponse()
        payload = r.read()
        c.close()
        return r.status, r.getheader("Content-Type") or "", payload

    def api(self, path, body):
        status, ctype, payload = self.request("POST", path, body)
        assert ctype.startswith("application/json"), (path, ctype)
        return status, json.loads(payload)

    def stop(self):
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hlslc", required=True)
    ap.add_argument("-v", action="store_true")
    args = ap.parse_args()
    phong = (ROOT / "samples/phong.fx").read_text()
    s = Server(args.hlslc)
    failures = []

    def check(name, cond, detail=""):
        if args.v or not cond:
            print(("ok   " if cond else "FAIL ") + name + ("" if cond else f": {detail}"))
        if not cond:
            failures.append(name)

    try:
        # The page and its assets, embedded in the binary.
        st, ct, body = s.request("GET", "/")
        check("GET / is the page", st == 200 and ct.startswith("text/html") and b"hlslc playground" in body, (st, ct))
        st, ct, body = s.request("GET", "/app.js")
        check("GET /app.js", st == 200 and "javascript" in ct and b"/api/compile" in body, (st, ct))
        st, ct, body = s.request("GET", "/style.css")
        check("GET /style.css", st == 200 and ct.startswith("text/css"), (st, ct))
        st, ct, body = s.request("GET", "/nothing")
        check("unknown page 404", st == 404 and json.loads(body)["ok"] is False, (st, body))
        st, ct, body = s.request("GET", "/api/compile")
        check("GET on an endpoint 405", st == 405 and "POST" in json.loads(body)["error"], (st, body))
        st, body = s.api("/api/nothing", {"source": ""})
        check("unknown endpoint 404", st == 404 and "/api/compile" in body["error"], (st, body))

        # Malformed requests.
        st, ct, body = s.request("POST", "/api/compile", b"{\"source\": ")
        check("bad JSON 400", st == 400 and "not valid JSON" in json.loads(body)["error"], (st, body))
        st, body = s.api("/api/compile", [1, 2])
        check("non-object 400", st == 400 and "object" in body["error"], (st, body))
        st, body = s.api("/api/compile", {"entry": "main", "profile": "ps_2_0"})
        check("missing source 400", st == 400 and "'source'" in body["error"], (st, body))
        st, body = s.api("/api/compile", {"source": 7, "profile": "ps_2_0"})
        check("source of the wrong type 400", st == 400 and "'source'" in body["error"], (st, body))
        st, body = s.api("/api/compile", {"source": "x", "profile": ["ps_2_0"]})
        check("profile of the wrong type 400", st == 400 and "'profile'" in body["error"], (st, body))
        st, body = s.api("/api/compile", {"source": "x" * (300 << 10), "profile": "ps_2_0"})
        check("source over 256 KB 400", st == 400 and "over the limit" in body["error"], (st, body))
        st, ct, body = s.request("POST", "/api/compile", b"{" + b" " * (1 << 20) + b"}")
        check("body over 1 MB 413", st == 413 and "too large" in json.loads(body)["error"], (st, body[:200]))
        st, ct, body = s.request("POST", "/api/compile", b"{}", {"Host": "evil.example:80", "Content-Type": "application/json"})
        check("foreign Host 403", st == 403, (st, body))
        st, ct, body = s.request("POST", "/api/compile", b'{"source": "\xff\xfe", "profile": "ps_2_0"}')
        check("invalid UTF-8 400", st == 400 and "not valid JSON" in json.loads(body)["error"], (st, body))
        st, body = s.api("/api/compile", {"source": "\u0001\u00e9\u4e2d float4 main() : COLOR { return 1; }", "profile": "ps_2_0"})
        check("odd characters compile to an answer", st == 200 and body["ok"] is False and body["diagnostics"], (st, body))

        # Compile: the listing, slots and the outline of the Phong sample.
        st, body = s.api("/api/compile", {"source": phong, "entry": "PS", "profile": "ps_2_0"})
        check("compile phong PS", st == 200 and body["ok"] and body["listing"].lstrip().startswith("//") and "ps_2_0" in body["listing"], (st, body))
        check("phong PS slots", body.get("slots") == {"total": 22, "alu": 22, "tex": 0}, body.get("slots"))
        check("outline", body["functions"] == ["VS", "PS"] and body["techniques"] == ["Phong", "Phong_VS20"], body)
        st, body = s.api("/api/compile", {"source": phong, "profile": "fx_2_0"})
        check("compile phong fx_2_0", st == 200 and body["ok"] and len(body["shaders"]) == 4, (st, body.get("shaders")))
        st, body = s.api("/api/compile", {"source": "float4 main() : COLOR { return K; }", "profile": "ps_2_0", "defines": {"K": "0.5"}})
        check("defines", st == 200 and body["ok"] and "0.5" in body["listing"], (st, body))
        st, body = s.api("/api/compile", {"source": BROKEN_PS, "profile": "ps_2_0"})
        d = body["diagnostics"][0] if body.get("diagnostics") else {}
        check("compile error", st == 200 and body["ok"] is False and body["listing"] == "" and body["slots"] is None, body)
        check("diagnostic X3000 at (4,5)", d.get("code") == "X3000" and d.get("line") == 4 and d.get("col") == 5 and
              d.get("severity") == "error" and d.get("file") == "playground.fx" and "return" in d.get("message", ""), d)
        st, body = s.api("/api/compile", {"source": '#include "/etc/hostname"\nfloat4 main() : COLOR { return 1; }', "profile": "ps_2_0"})
        codes = [x["code"] for x in body.get("diagnostics", [])]
        check("#include is refused", st == 200 and body["ok"] is False and "X1507" in codes, body)
        st, body = s.api("/api/compile", {"source": FLAT_PS, "profile": "ps_2_0"})
        ctl = {c["name"]: c for c in body.get("controls", [])}
        check("controls from annotations", ctl.get("Tint", {}).get("widget") == "color" and ctl["Tint"]["label"] == "Tint" and
              ctl["Tint"]["values"] == [0.25, 0.5, 1, 1] and ctl.get("Gain", {}).get("widget") == "slider" and
              ctl["Gain"]["max"] == 4, ctl)

        st, body = s.api("/api/compile", {"source": CONTROLS_PS, "profile": "ps_2_0"})
        ctl = {c["name"]: c for c in body.get("controls", [])}
        check("controls: hidden, no default, int, widened range, no static or matrix", set(ctl) == {"NoDefault", "Count", "Wide"} and
              ctl["NoDefault"]["values"] == [0, 0, 0] and ctl["NoDefault"]["widget"] == "number" and
              ctl["Count"]["label"] == "How many" and ctl["Count"]["step"] == 1 and ctl["Count"]["widget"] == "slider" and
              ctl["Wide"]["max"] == 5 and ctl["Wide"]["min"] == 0, ctl)

        # Fit.
        st, body = s.api("/api/fit", {"source": phong})
        ps = [e for e in body.get("entries", []) if e["stage"] == "pixel"]
        check("fit phong", st == 200 and body["ok"] and ps and ps[0]["lowest"] == "ps_2_0", body)
        st, body = s.api("/api/fit", {"source": phong, "entry": "VS", "stage": "vs"})
        e = body.get("entries", [{}])[0]
        check("fit one entry", st == 200 and body["ok"] and e.get("lowest") == "vs_1_1" and
              [r["slots"] for r in e["profiles"]][0] == 15, body)
        st, body = s.api("/api/fit", {"source": phong, "stage": "gs"})
        check("fit bad stage 400", st == 400, body)

        # Render.
        bind = {"matWorldViewProj": "WORLDVIEWPROJECTION", "matWorld": "WORLD", "vecEye": "VIEWPOSITION",
                "vecLightDir": [-0.45, 0.55, 0.70, 0]}
        st, body = s.api("/api/render", {"source": phong, "technique": "Phong", "width": 64, "height": 48, "params": bind})
        png = base64.b64decode(body.get("image", ",").split(",", 1)[1]) if body.get("ok") else b""
        check("render phong", st == 200 and body["ok"] and png[:8] == b"\x89PNG\r\n\x1a\n" and body["width"] == 64 and
              int.from_bytes(png[16:20], "big") == 64 and int.from_bytes(png[20:24], "big") == 48, body)
        check("render stats", body.get("stats", {}).get("pixels", 0) > 500, body.get("stats"))
        st, body = s.api("/api/render", {"source": FLAT_PS, "ps": {"entry": "main", "profile": "ps_2_0"}, "width": 8, "height": 8})
        img1 = body.get("image")
        st, body = s.api("/api/render", {"source": FLAT_PS, "ps": {"entry": "main", "profile": "ps_2_0"}, "width": 8, "height": 8,
                                         "params": {"Gain": 0.5, "Unused": [1, 2]}})
        check("render params change the image", st == 200 and body["ok"] and img1 and body["image"] != img1, body)
        st, body = s.api("/api/render", {"source": FLAT_PS, "ps": {"entry": "main", "profile": "ps_2_0"}, "width": 4, "height": 4,
                                         "params": {"Gain": 1e300, "Tint": [-1e300, 0, 0, 1]}})
        check("render with numbers beyond float", st == 200 and body["ok"], body)
        st, body = s.api("/api/render", {"source": FLAT_PS, "ps": {"entry": "main", "profile": "ps_2_0"}, "precision": "fp16"})
        check("render precision fp16", st == 200 and body["ok"] and body["precision"] == "fp16", body)
        st, body = s.api("/api/render", {"source": phong, "width": 513, "height": 64})
        check("render over 512 400", st == 400 and "from 1 to 512" in body["error"], body)
        st, body = s.api("/api/render", {"source": phong, "precision": "fp8"})
        check("render bad precision 400", st == 400 and "fp24" in body["error"], body)
        st, body = s.api("/api/render", {"source": phong, "params": {"vecEye": {"x": 1}}})
        check("render bad params 400", st == 400, body)
        st, body = s.api("/api/render", {"source": BROKEN_PS, "ps": {"entry": "main", "profile": "ps_2_0"}})
        check("render of a broken shader", st == 200 and body["ok"] is False and "X3000" in body["diagnostics"], body)

        # Trade (compiler/trade): the technique at four precision models against the reference.
        st, body = s.api("/api/trade", {"source": phong, "technique": "Phong", "width": 32, "height": 32, "params": bind})
        names = [r["variant"] for r in body.get("rows", [])]
        check("trade", st == 200 and body["ok"] and names == ["Phong/fp32", "Phong/fp24", "Phong/fp16", "Phong/pp"] and
              "<svg" in body["svg"] and body["reference"] == "Phong", (st, body))
        st, body = s.api("/api/trade", {"source": phong, "width": 1000})
        check("trade over 512 400", st == 400, body)

        # Several requests at once: each is answered (200, or 503 when the server is busy), none is lost.
        results = []
        def one():
            results.append(s.api("/api/compile", {"source": phong, "entry": "PS", "profile": "ps_2_0"})[0])
        threads = [threading.Thread(target=one) for _ in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        check("concurrent requests", len(results) == 8 and set(results) <= {200, 503} and 200 in results, results)
        # A second server cannot take the port of the first.
        r = subprocess.run([args.hlslc, "serve", "--port", str(s.port)], capture_output=True, text=True, timeout=10)
        check("port in use", r.returncode == 1 and "cannot bind" in r.stderr, (r.returncode, r.stderr))
    finally:
        s.stop()

    # The time limit: the worker is stopped and the answer is 504; the server goes on serving.
    t = Server(args.hlslc, "--time-limit", "1")
    try:
        st, body = t.api("/api/fit", {"source": SLOW_FX})
        check("time limit 504", st == 504 and "longer than the limit of 1 s" in body["error"], (st, body))
        st, body = t.api("/api/compile", {"source": FLAT_PS, "profile": "ps_2_0"})
        check("served after a timeout", st == 200 and body["ok"], (st, body))
    finally:
        t.stop()

    # Command-line errors.
    for bad, text in ((["--port", "70000"], "--port"), (["--jobs", "0"], "--jobs"), (["--time-limit", "x"], "--time-limit"),
                      (["--bogus"], "unknown argument"), (["--host"], "needs a value")):
        r = subprocess.run([args.hlslc, "serve", *bad], capture_output=True, text=True, timeout=10)
        check(f"serve {' '.join(bad)} exits 2", r.returncode == 2 and text in r.stderr, (r.returncode, r.stderr))
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("serve api: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

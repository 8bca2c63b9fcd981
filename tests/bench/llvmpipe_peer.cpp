// Peer benchmark (not a test; docs/vm.md "Peer benchmark"): the reference workload of
// shared/reference/performance-anchors.md rendered in one run by Mesa's llvmpipe (an off-screen OSMesa context,
// the article's Phong shaders translated to GLSL by hand below) and by the hlslc VM, frames alternating between
// the two so that the machine's load hits both; prints one JSON line with both timings and their ratio.
//   build/tests/hlslc_peer_bench [scene.toml] [--frames N] [--threads T] [--size WxH] [--out DIR] [--jit]
//                                [--jit-unfused]
// (--jit: the VM's shaders on the LLVM JIT, vm/jit; only in a build with -DHLSLC_JIT=ON; --jit-unfused: the
// same without the fused fragment stage, vm::jit::Engine::fragments, for comparisons)
// The scene (default samples/bench/phong1024.toml) goes through the project's scene library: the VM renders it
// with scene::Render, and GL gets the same mesh (scene::MakeMesh), the same matrices and constants
// (scene::SemanticValue and the scene's [params]), the same culling, clear colour and size.
//
// Threads: --threads 1 runs llvmpipe with LP_NUM_THREADS=0, which rasterises and shades in the calling thread
// (no rasteriser threads at all); --threads T > 1 sets LP_NUM_THREADS=T: T rasteriser threads shade the bins
// while the calling thread does vertex shading, setup and binning, then waits in glFinish. The VM gets T as
// Scene::threads (vm::DrawOptions::threads).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compiler/scene/scene.h"
#ifdef HLSLC_PEER_JIT
#include <memory>

#include "vm/jit/jit.h"
#endif

using namespace hlslc;
using Clock = std::chrono::steady_clock;

namespace {

// The article's Phong vertex shader (samples/phong.fx, VS) in GLSL 1.30. The matrices are uploaded row by row
// with transpose = GL_TRUE, so GLSL's `v * M` is HLSL's mul(v, M) with D3D's row vectors. HLSL's implicit
// conversions are written out: normalize(mul(Pos, matWorld)) normalizes all four components before the float3
// truncation, mul(float3, float4x4) uses the upper-left 3x3, and float4 - float3 drops w.
const char* kVertexShader = R"(#version 130
uniform mat4 matWorldViewProj;
uniform mat4 matWorld;
uniform vec4 vecLightDir;
uniform vec4 vecEye;
// D3D9 samples pixel (i, j) at the point (i, j) of the viewport, GL at (i + 0.5, j + 0.5): half a pixel right
// and (GL's y grows upwards) half a pixel down, in clip space.
uniform vec2 halfPixel;
in vec4 Pos;
in vec3 Normal;
out vec3 Light;
out vec3 Norm;
out vec3 View;
void main()
{
    gl_Position = Pos * matWorldViewProj;
    Light = vecLightDir.xyz;
    vec3 PosWorld = normalize(Pos * matWorld).xyz;
    View = vecEye.xyz - PosWorld;
    Norm = Normal * mat3(matWorld);
    gl_Position.xy += halfPixel * gl_Position.w;
}
)";

// The article's Phong pixel shader (samples/phong.fx, PS): float4 diff = saturate(scalar) replicates the scalar,
// 2 * diff * Normal takes diff's xyz.
const char* kPixelShader = R"(#version 130
in vec3 Light;
in vec3 Norm;
in vec3 View;
out vec4 color;
void main()
{
    vec4 diffuse = vec4(1.0, 0.0, 0.0, 1.0);
    vec4 ambient = vec4(0.1, 0.0, 0.0, 1.0);
    vec3 Normal = normalize(Norm);
    vec3 LightDir = normalize(Light);
    vec3 ViewDir = normalize(View);
    vec4 diff = vec4(clamp(dot(Normal, LightDir), 0.0, 1.0));
    vec3 Reflect = normalize(2.0 * diff.xyz * Normal - LightDir);
    vec4 specular = vec4(pow(clamp(dot(Reflect, ViewDir), 0.0, 1.0), 8.0));
    color = ambient + diffuse * diff + specular;
}
)";

struct Options {
  std::string scene;
  int frames = 11, threads = 1, width = 0, height = 0;
  std::string out;
  bool jit = false, unfused = false;
};

bool ParseOptions(int argc, char** argv, Options& o, std::string& error) {
  o.scene = std::string(HLSLC_SOURCE_DIR) + "/samples/bench/phong1024.toml";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        error = std::string(name) + " needs a value";
        return nullptr;
      }
      return argv[++i];
    };
    auto number = [&](const char* name, int lo, int hi, int& out) {
      const char* v = value(name);
      if (!v) return false;
      char* end = nullptr;
      long n = std::strtol(v, &end, 10);
      if (*v == 0 || *end != 0 || n < lo || n > hi) {
        error = std::string(name) + " takes a number from " + std::to_string(lo) + " to " + std::to_string(hi);
        return false;
      }
      out = int(n);
      return true;
    };
    if (a == "--frames") {
      if (!number("--frames", 1, 100000, o.frames)) return false;
    } else if (a == "--threads") {
      if (!number("--threads", 1, 64, o.threads)) return false;
    } else if (a == "--size") {
      const char* v = value("--size");
      if (!v) return false;
      if (std::sscanf(v, "%dx%d", &o.width, &o.height) != 2 || o.width < 1 || o.height < 1 ||
          o.width > scene::kMaxImageSide || o.height > scene::kMaxImageSide) {
        error = "--size takes WxH (each side 1 to " + std::to_string(scene::kMaxImageSide) + ")";
        return false;
      }
    } else if (a == "--jit" || a == "--jit-unfused") {
#ifdef HLSLC_PEER_JIT
      o.jit = true;
      o.unfused = o.unfused || a == "--jit-unfused";
#else
      error = a + ": this hlslc_peer_bench was built without the JIT (-DHLSLC_JIT=ON)";
      return false;
#endif
    } else if (a == "--out") {
      const char* v = value("--out");
      if (!v) return false;
      o.out = v;
    } else if (a == "-h" || a == "--help") {
      error = "usage: hlslc_peer_bench [scene.toml] [--frames N] [--threads T] [--size WxH] [--out DIR] [--jit] [--jit-unfused]";
      return false;
    } else if (!a.empty() && a[0] != '-') {
      o.scene = a;
    } else {
      error = "unknown option '" + a + "'";
      return false;
    }
  }
  return true;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// The GL side: an OSMesa context with a 1x1 window-system buffer (never drawn) and a framebuffer object of the
// scene's size (RGBA8 + 24-bit depth), so a frame is clear + draw + glFinish with no copy to client memory.
class GlPeer {
 public:
  ~GlPeer() {
    if (ctx_) OSMesaDestroyContext(ctx_);
  }

  bool Init(const scene::Scene& sc, const vm::Mesh& mesh, int threads, std::string& error) {
    // Read by llvmpipe when OSMesa creates its screen (the first context of the process).
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);
    lpNumThreads_ = threads == 1 ? 0 : threads;
    setenv("LP_NUM_THREADS", std::to_string(lpNumThreads_).c_str(), 1);
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (!ctx_) return Fail(error, "OSMesaCreateContextExt failed");
    if (!OSMesaMakeCurrent(ctx_, window_, GL_UNSIGNED_BYTE, 1, 1)) return Fail(error, "OSMesaMakeCurrent failed");
    renderer_ = Str(GL_RENDERER);
    version_ = Str(GL_VERSION);
    if (renderer_.find("llvmpipe") == std::string::npos)
      return Fail(error, "OSMesa's renderer is '" + renderer_ + "', not llvmpipe");
    w_ = sc.width, h_ = sc.height;

    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    GLuint rb[2];
    glGenRenderbuffers(2, rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[0]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w_, h_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
    glBindRenderbuffer(GL_RENDERBUFFER, rb[1]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w_, h_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) return Fail(error, "framebuffer incomplete");

    if (!BuildProgram(error) || !Upload(sc, mesh, error) || !Bind(sc, error)) return false;

    glViewport(0, 0, w_, h_);
    glClearColor(sc.clear[0], sc.clear[1], sc.clear[2], sc.clear[3]);
    glClearDepth(1.0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);  // the VM's z-buffer: LESS, cleared to 1
    // D3D's clip space has z in [0, w]; GL 4.5's clip control takes it as it is (else the depth range is [0.5, 1],
    // which changes no test: the sphere is far from both planes).
    // libOSMesa does not export every entry point: the newer ones come from OSMesaGetProcAddress.
    auto clipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
    if (clipControl && HasExtension("GL_ARB_clip_control")) clipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    getQuery_ = reinterpret_cast<PFNGLGETQUERYOBJECTUI64VPROC>(OSMesaGetProcAddress("glGetQueryObjectui64v"));
    if (!getQuery_) return Fail(error, "no glGetQueryObjectui64v");
    // D3DCULL_CCW removes the triangles that look counter-clockwise in the image; so does GL with clockwise front
    // faces and GL_BACK culled (the image is the same picture in both, whichever way each counts y).
    if (sc.cull == vm::Cull::None) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      glFrontFace(sc.cull == vm::Cull::CCW ? GL_CW : GL_CCW);
    }
    glGenQueries(1, &query_);
    if (GLenum e = glGetError()) return Fail(error, "GL error " + std::to_string(e) + " during set-up");
    return true;
  }

  // One frame; returns its wall time in ms (glFinish included). `count` counts the fragments that pass the depth
  // test with an occlusion query (left out of the timed frames).
  double Frame(bool count) {
    auto t0 = Clock::now();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (count) glBeginQuery(GL_SAMPLES_PASSED, query_);
    glDrawElements(topology_, indexCount_, GL_UNSIGNED_INT, nullptr);
    if (count) glEndQuery(GL_SAMPLES_PASSED);
    glFinish();
    double ms = Ms(t0, Clock::now());
    if (count) {
      GLuint64 n = 0;
      getQuery_(query_, GL_QUERY_RESULT, &n);
      fragments_ = n;
    }
    return ms;
  }

  // The colour buffer as RGBA8, top row first (GL reads bottom-up).
  std::vector<uint8_t> Pixels() {
    std::vector<uint8_t> px(size_t(w_) * size_t(h_) * 4), flipped(px.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    size_t row = size_t(w_) * 4;
    for (int y = 0; y < h_; ++y) std::memcpy(&flipped[size_t(y) * row], &px[size_t(h_ - 1 - y) * row], row);
    return flipped;
  }

  uint64_t fragments() const { return fragments_; }
  int lpNumThreads() const { return lpNumThreads_; }
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }

 private:
  static bool Fail(std::string& error, const std::string& msg) {
    error = "llvmpipe: " + msg;
    return false;
  }
  static std::string Str(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
  }
  static bool HasExtension(const char* name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
      const GLubyte* e = glGetStringi(GL_EXTENSIONS, GLuint(i));
      if (e && std::strcmp(reinterpret_cast<const char*>(e), name) == 0) return true;
    }
    return false;
  }

  bool CompileShader(GLenum kind, const char* src, GLuint& out, std::string& error) {
    out = glCreateShader(kind);
    glShaderSource(out, 1, &src, nullptr);
    glCompileShader(out);
    GLint ok = 0;
    glGetShaderiv(out, GL_COMPILE_STATUS, &ok);
    if (ok) return true;
    char log[4096] = {};
    glGetShaderInfoLog(out, sizeof log, nullptr, log);
    return Fail(error, std::string(kind == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log);
  }

  bool BuildProgram(std::string& error) {
    GLuint vs = 0, fs = 0;
    if (!CompileShader(GL_VERTEX_SHADER, kVertexShader, vs, error) || !CompileShader(GL_FRAGMENT_SHADER, kPixelShader, fs, error))
      return false;
    prog_ = glCreateProgram();
    glAttachShader(prog_, vs);
    glAttachShader(prog_, fs);
    glBindAttribLocation(prog_, 0, "Pos");
    glBindAttribLocation(prog_, 1, "Normal");
    glBindFragDataLocation(prog_, 0, "color");
    glLinkProgram(prog_);
    GLint ok = 0;
    glGetProgramiv(prog_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      glGetProgramInfoLog(prog_, sizeof log, nullptr, log);
      return Fail(error, std::string("link: ") + log);
    }
    glUseProgram(prog_);
    return true;
  }

  // The mesh's POSITION and NORMAL (float4 per vertex, as the VM fetches them) and its indices, in buffers.
  bool Upload(const scene::Scene&, const vm::Mesh& mesh, std::string& error) {
    const vm::Attribute *pos = nullptr, *nrm = nullptr;
    for (const vm::Attribute& a : mesh.attributes) {
      if (a.index != 0) continue;
      if (a.usage == isa::DclUsage::Position) pos = &a;
      if (a.usage == isa::DclUsage::Normal) nrm = &a;
    }
    if (!pos || !nrm) return Fail(error, "the mesh has no POSITION0 or NORMAL0");
    GLuint vao = 0, buf[3];
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(3, buf);
    const vm::Attribute* attrs[2] = {pos, nrm};
    for (GLuint k = 0; k < 2; ++k) {
      glBindBuffer(GL_ARRAY_BUFFER, buf[k]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(attrs[k]->data.size() * sizeof(attrs[k]->data[0])), attrs[k]->data.data(),
                   GL_STATIC_DRAW);
      glVertexAttribPointer(k, k == 0 ? 4 : 3, GL_FLOAT, GL_FALSE, sizeof(float) * 4, nullptr);
      glEnableVertexAttribArray(k);
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(), GL_STATIC_DRAW);
    indexCount_ = GLsizei(mesh.indices.size());
    // D3D strips reverse every other triangle's winding as GL's do.
    topology_ = mesh.topology == vm::Topology::TriangleStrip ? GL_TRIANGLE_STRIP : GL_TRIANGLES;
    return true;
  }

  // Uniforms from the scene's [params] (a standard semantic through scene::SemanticValue, else the numbers);
  // every uniform of the GLSL program must get a value.
  bool Bind(const scene::Scene& sc, std::string& error) {
    const char* names[] = {"matWorldViewProj", "matWorld", "vecLightDir", "vecEye"};
    for (const char* name : names) {
      const scene::Param* p = nullptr;
      for (const scene::Param& q : sc.params)
        if (q.name == name) p = &q;
      if (!p) return Fail(error, std::string("the scene binds no '") + name + "' (the Phong effect's parameter)");
      std::vector<float> v = p->values;
      if (!p->semantic.empty()) {
        auto s = scene::SemanticValue(p->semantic, sc);
        if (!s) return Fail(error, std::string("parameter '") + name + "': unknown semantic '" + p->semantic + "'");
        v = *s;
      }
      GLint loc = glGetUniformLocation(prog_, name);
      bool matrix = std::strncmp(name, "mat", 3) == 0;
      if (v.size() != (matrix ? 16u : 4u)) return Fail(error, std::string("parameter '") + name + "': wrong number of values");
      if (matrix) glUniformMatrix4fv(loc, 1, GL_TRUE, v.data());  // row by row: GLSL's v * M is HLSL's mul(v, M)
      else glUniform4fv(loc, 1, v.data());
    }
    glUniform2f(glGetUniformLocation(prog_, "halfPixel"), 1.f / float(w_), -1.f / float(h_));
    return true;
  }

  OSMesaContext ctx_ = nullptr;
  uint8_t window_[4] = {};
  int w_ = 0, h_ = 0, lpNumThreads_ = 0;
  GLuint fbo_ = 0, prog_ = 0, query_ = 0;
  GLsizei indexCount_ = 0;
  GLenum topology_ = GL_TRIANGLES;
  PFNGLGETQUERYOBJECTUI64VPROC getQuery_ = nullptr;
  uint64_t fragments_ = 0;
  std::string renderer_, version_;
};

// The hlslc side: the scene library's render (compile, bind, draw), the code path of `hlslc render --bench`
// with one frame a call (Scene::frames = 1) so that the rounds can alternate; the time is that frame's
// (RenderResult::frameSeconds: the target's clear and vm::Draw), as the GL frame leaves the shader compile out.
struct VmFrameResult {
  double ms = 0;
  scene::RenderResult result;
};

// The target of the last frame is kept (as `hlslc render --bench` keeps it over its frames and GL its framebuffer
// object): a frame clears it but allocates nothing.
bool VmFrame(const scene::Scene& sc, VmFrameResult& out, std::string& error) {
  vm::Target target = std::move(out.result.target);
  out.result = {};
  out.result.target = std::move(target);
  if (!scene::Render(sc, out.result, error)) return false;
  out.ms = (out.result.frameSeconds.empty() ? out.result.drawSeconds : out.result.frameSeconds.back()) * 1e3;
  return true;
}

uint8_t ToByte(float f) {  // as scene::EncodeImages writes a PNG
  f = std::isnan(f) ? 0 : std::clamp(f, 0.f, 1.f);
  return uint8_t(std::lround(f * 255));
}

// The two images in 8-bit RGB (GL's colour buffer is RGBA8; the VM's float target is quantised as its PNG is).
struct Comparison {
  int maxAbs = 0;          // over every pixel
  int maxAbsCovered = 0;   // over the pixels both renderers drew
  double meanAbs = 0;
  uint64_t differing = 0;  // pixels with a channel more than 1 apart (beyond a rounding step)
  uint64_t coverage = 0;   // pixels drawn by one renderer and left at the clear colour by the other
};

Comparison Compare(const std::vector<uint8_t>& gl, const vm::Target& t, const std::array<float, 4>& clear) {
  Comparison c;
  uint64_t sum = 0;
  const size_t n = size_t(t.width) * size_t(t.height);
  uint8_t bg[3] = {ToByte(clear[0]), ToByte(clear[1]), ToByte(clear[2])};
  for (size_t i = 0; i < n; ++i) {
    int worst = 0;
    bool glBg = true, vmBg = true;
    for (size_t k = 0; k < 3; ++k) {
      int a = gl[i * 4 + k], b = ToByte(t.rgba[i * 4 + k]);
      int d = std::abs(a - b);
      sum += uint64_t(d);
      worst = std::max(worst, d);
      glBg = glBg && a == bg[k];
      vmBg = vmBg && b == bg[k];
    }
    c.maxAbs = std::max(c.maxAbs, worst);
    if (!glBg && !vmBg) c.maxAbsCovered = std::max(c.maxAbsCovered, worst);
    c.differing += worst > 1;
    c.coverage += glBg != vmBg;
  }
  c.meanAbs = n ? double(sum) / double(n * 3) : 0;
  return c;
}

bool WritePngs(const std::string& dir, const std::vector<uint8_t>& gl, const vm::Target& vmTarget, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create '" + dir + "': " + ec.message();
    return false;
  }
  vm::Target glTarget;
  glTarget.Resize(vmTarget.width, vmTarget.height, {0, 0, 0, 1});
  for (size_t i = 0; i < gl.size(); ++i) glTarget.rgba[i] = float(gl[i]) / 255.f;
  auto a = scene::EncodeImages(dir + "/llvmpipe.png", glTarget, error);
  if (a.empty()) return false;
  auto b = scene::EncodeImages(dir + "/hlslc.png", vmTarget, error);
  if (b.empty()) return false;
  a.insert(a.end(), b.begin(), b.end());
  return scene::WriteFiles(a, error);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string error;
  if (!ParseOptions(argc, argv, o, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  scene::Scene sc;
  if (!scene::LoadScene(o.scene, sc, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  if (o.width) sc.width = o.width, sc.height = o.height;
  // The GLSL above is the Phong effect's: another scene would render something else on the two sides.
  if (std::filesystem::path(sc.effect).filename() != "phong.fx" || sc.technique != "Phong") {
    std::fprintf(stderr, "%s: the peer benchmark renders the Phong effect (effect = phong.fx, technique = \"Phong\")\n",
                 o.scene.c_str());
    return 1;
  }
  vm::Mesh mesh;
  if (!scene::MakeMesh(sc, mesh, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  GlPeer gl;
  if (!gl.Init(sc, mesh, o.threads, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  sc.frames = 1;
  sc.threads = o.threads;  // vm::DrawOptions::threads, as `hlslc render --threads T` passes it
#ifdef HLSLC_PEER_JIT
  std::unique_ptr<vm::jit::Engine> jit;
  if (o.jit) {  // as `hlslc render --jit`: both shaders on the JIT (the first frame below compiles them)
    jit = vm::jit::Engine::Create(error);
    if (!jit) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    jit->fragments = !o.unfused;
    sc.engine = jit.get();
  }
#endif

  // A first, untimed frame on each side: llvmpipe JIT-compiles its shader variants on the first draw; it also
  // gives the fragment counts and the images.
  gl.Frame(true);
  std::vector<uint8_t> glPixels = gl.Pixels();
  VmFrameResult first;
  if (!VmFrame(sc, first, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  Comparison cmp = Compare(glPixels, first.result.target, sc.clear);
  if (!o.out.empty() && !WritePngs(o.out, glPixels, first.result.target, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }

  // Timed rounds: one frame each, the order swapped every round.
  std::vector<double> glMs, vmMs;
  VmFrameResult r;
  for (int f = 0; f < o.frames; ++f) {
    for (int side = 0; side < 2; ++side) {
      if ((side == 0) == (f % 2 == 0)) {
        glMs.push_back(gl.Frame(false));
      } else {
        if (!VmFrame(sc, r, error)) {
          std::fprintf(stderr, "%s\n", error.c_str());
          return 1;
        }
        vmMs.push_back(r.ms);
      }
    }
  }
  const double glFrame = Median(glMs), vmFrame = Median(vmMs);
  const uint64_t glFrags = gl.fragments(), vmFrags = first.result.stats.pixels;
  auto perFragment = [](double ms, uint64_t n) { return n ? ms * 1e6 / double(n) : 0.0; };
  nlohmann::json j;
  j["llvmpipe"] = {{"frame_ms", glFrame},
                   {"fragments", glFrags},
                   {"ns_per_fragment", perFragment(glFrame, glFrags)},
                   {"threads", o.threads},
                   {"lp_num_threads", gl.lpNumThreads()},
                   {"renderer", gl.renderer()},
                   {"gl_version", gl.version()}};
  j["hlslc"] = {{"frame_ms", vmFrame},
                {"fragments", vmFrags},
                {"ns_per_fragment", perFragment(vmFrame, vmFrags)},
                {"threads", sc.threads},
                {"engine", o.jit ? (o.unfused ? "jit-unfused" : "jit") : "interpreter"}};
  j["ratio"] = glFrame > 0 ? vmFrame / glFrame : 0.0;
  j["ratio_per_fragment"] = glFrags && vmFrags ? perFragment(vmFrame, vmFrags) / perFragment(glFrame, glFrags) : 0.0;
  j["image"] = {{"max_abs_diff", cmp.maxAbs},
                {"max_abs_diff_covered", cmp.maxAbsCovered},
                {"mean_abs_diff", cmp.meanAbs},
                {"pixels_differing", cmp.differing},
                {"coverage_differing", cmp.coverage},
                {"pixels", uint64_t(sc.width) * uint64_t(sc.height)}};
  j["options"] = {{"scene", o.scene},
                  {"frames", o.frames},
                  {"threads", o.threads},
                  {"size", std::to_string(sc.width) + "x" + std::to_string(sc.height)},
                  {"out", o.out},
                  {"jit", o.jit}};
  std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  return 0;
}

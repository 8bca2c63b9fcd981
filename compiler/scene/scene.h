// Scenes for the virtual GPU: meshes, camera, parameter binding by name, register or standard semantic,
// TOML scene files, and image output (8-bit PNG, float PFM). Composes the compiler (for .fx sources) and the VM.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vm/exec/numerics.h"
#include "vm/raster/pipeline.h"

namespace hlslc::driver {
struct CompileResult;
}

namespace hlslc::scene {

// Limits (docs/scenes.md): a scene beyond them is an error that names the limit, before anything is allocated.
constexpr int kMaxImageSide = 8192;                  // width and height
constexpr int64_t kMaxImagePixels = int64_t(1) << 24;  // 16 Mpixel (4096x4096): 20 bytes a pixel, 320 MB
constexpr int64_t kMaxMeshVertices = 1000000;        // built-in meshes and OBJ files
constexpr int64_t kMaxMeshTriangles = 2000000;
constexpr int kMaxTextureSide = 4096;                // procedural and PNG textures
constexpr uint64_t kMaxObjBytes = uint64_t(256) << 20;

// `p` relative to `baseDir` (the scene's directory); unchanged when absolute or when baseDir is empty.
std::string ResolvePath(const std::string& baseDir, const std::string& p);

using Mat4 = std::array<std::array<float, 4>, 4>;  // row-vector convention: v' = v * M (D3D)
Mat4 Identity();
Mat4 Multiply(const Mat4& a, const Mat4& b);
Mat4 Transpose(const Mat4& m);
std::optional<Mat4> Inverse(const Mat4& m);
Mat4 LookAtRH(std::array<float, 3> eye, std::array<float, 3> at, std::array<float, 3> up);
Mat4 PerspectiveFovRH(float fovYRadians, float aspect, float zn, float zf);

vm::Mesh MakeQuad();  // full-screen quad in clip space: POSITION (x, y, 0, 1), TEXCOORD0 (u, v)
vm::Mesh MakeSphere(int slices, int stacks, float radius);
vm::Mesh MakePlane(float size);
vm::Mesh MakeCube(float size);
vm::Mesh MakeTorus(int slices, int rings, float major, float minor);
// Wavefront OBJ (tinyobjloader): positions, normals (computed when absent), texture coordinates (v flipped).
bool LoadObj(const std::string& path, vm::Mesh& mesh, std::string& error);

struct ShaderSource {
  std::string file;     // .fx/.hlsl source or compiled bytecode (.bin/.fxo/.vso/.pso)
  std::string entry;    // for sources
  std::string profile;  // for sources
};

// A binding for one parameter: numbers, a standard semantic name (WORLD, VIEWPOSITION, ...), or a register.
struct Param {
  std::string name;  // constant-table name, or c#/i#/b# for a register
  std::vector<float> values;
  std::string semantic;
  std::string where;  // "scene.toml(12)" for messages; empty on the command line
};

struct TextureDesc {
  std::string name;        // a texture parameter (texture ColorMap) or a sampler (sampler2D s)
  std::string where;       // "scene.toml(12)" for messages; empty on the command line
  std::string file;        // PNG (resolved against the scene's directory by LoadScene)
  std::string procedural;  // checker | normalmap | cube | constant | normalize_cube | pow_lut
  int width = 256, height = 256;
  int squares = 8;         // checker squares / bumps per side
  float bumpiness = 0.5f;
  float exponent = 16;     // pow_lut: texel (u, v) = u^exponent
  std::array<float, 4> colorA{1, 1, 1, 1}, colorB{0.1f, 0.1f, 0.1f, 1};
  // sampler state overrides (else the effect's sampler_state, else linear filtering with wrap)
  std::string minFilter, magFilter, mipFilter, addressU, addressV;
};

bool MakeTexture(const TextureDesc& d, vm::Texture& t, std::string& error);

// Reads a source file (the effect, a shader, an #include) by path; nullopt when it cannot (errno says why).
using FileReader = std::function<std::optional<std::string>(const std::string& path)>;
// One variant of a scene for `hlslc trade` ([[variants]] tables): what it changes of the scene's shaders and
// numeric model. Unset fields keep the scene's.
struct Variant {
  std::string name;
  std::string where;        // "scene.toml(12)" for messages
  std::string effect;       // another .fx (resolved against the scene's directory), else the scene's
  std::string technique;    // a technique of the effect
  ShaderSource vs, ps;      // [variants.vs] / [variants.ps]: shaders instead of the effect
  std::vector<std::pair<std::string, std::string>> defines;  // /D NAME=VALUE for every compile of the variant
  std::optional<vm::Precision> precision;
  std::optional<vm::MathMode> math;
};

struct Scene {
  std::string effect, technique;  // .fx and technique, or:
  ShaderSource vs, ps;
  bool quad = false;              // full-screen quad (with the given vertex shader, else a pass-through one)
  std::string meshKind = "sphere";
  std::string meshFile;  // obj
  std::array<int, 2> segments{64, 32};
  float radius = 1, size = 2, minorRadius = 0.35f;
  std::array<float, 3> eye{0, 0, 2.6f}, target{0, 0, 0}, up{0, 1, 0};
  float fovDegrees = 50, zNear = 0.1f, zFar = 100;
  std::array<float, 4> clear{0, 0, 0, 1};
  int width = 256, height = 256;
  vm::Cull cull = vm::Cull::CCW;
  std::vector<Param> params;
  std::vector<TextureDesc> textures;
  vm::Numerics numerics;  // precision model and operation accuracy (keys `precision`, `math`)
  // Runs the shaders instead of the interpreter where it can (hlslc render --jit: vm/jit); not owned, not a key.
  vm::ShaderEngine* engine = nullptr;
  std::string baseDir;  // the scene file's directory ("" for "scene.toml": the working directory)
  // Where the effect, shader sources and their #includes come from; empty: the file system. The playground
  // (hlslc serve) serves the source from memory and refuses every other path.
  FileReader readFile;
  // A parameter or texture the scene names that the shaders do not have is an error (a misspelt name would
  // otherwise pass silently); false ignores it (the playground sends a value for every control, used or not).
  bool strictNames = true;
  std::vector<std::pair<std::string, std::string>> defines;  // /D for every compile (a variant's defines)
  std::vector<Variant> variants;  // [[variants]] (hlslc trade)
  std::array<float, 3> worldOffset{0, 0, 0};  // the WORLD semantic translates by this (hlslc trade's world_offset)
  std::string reference;          // the variant errors are measured against (`reference = "name"`; else the first)
  // How the draw runs (hlslc render --threads/--bench): threads of the rasterizer (the image is the same bits
  // for every count) and how many times the frame is drawn after one compile (the timings of each go to
  // RenderResult::frameSeconds; the image is the last frame's).
  int threads = 1;
  int frames = 1;
};

// Loads and checks a scene file. Errors are complete messages: "scene.toml(12): error: 'size' must be ...".
bool LoadScene(const std::string& path, Scene& scene, std::string& error);

struct RenderResult {
  vm::Target target;
  vm::DrawStats stats;
  std::string diagnostics;  // compiler output (warnings)
  std::vector<uint32_t> vsTokens, psTokens;  // the bytecode that was drawn (slot counts for hlslc trade)
  double drawSeconds = 0;   // wall time of the draw alone (no compile, no texture set-up)
  std::vector<double> frameSeconds;  // per frame (Scene::frames): clearing the target and the draw
};

bool Render(const Scene& scene, RenderResult& out, std::string& error);

// Compiles the scene's effect as fx_2_0 with its defines, through its reader (else the file system) into `result`,
// its text into `source`. The compiler's messages are appended to `diagnostics` in either case; false with
// `error` ("cannot open 'x': reason", "cannot compile 'x'") when the effect cannot be read or does not compile.
bool CompileEffect(const Scene& scene, std::string& source, driver::CompileResult& result, std::string& diagnostics,
                   std::string& error);

// The pieces of a render that another renderer needs to draw the same scene (the peer benchmark,
// tests/bench/llvmpipe_peer.cpp): the value of a standard semantic (WORLD, VIEWPOSITION, WORLDVIEWPROJECTION,
// ... with INVERSE/TRANSPOSE; matrices as 16 values row by row, D3D's row-vector convention), nullopt when the
// name is not one; and the mesh the scene draws (the full-screen quad for a pixel-shader-only scene).
std::optional<std::vector<float>> SemanticValue(const std::string& semantic, const Scene& scene);
bool MakeMesh(const Scene& scene, vm::Mesh& mesh, std::string& error);

// The scene with `v` applied: its effect/technique or shaders, defines, precision and math.
Scene WithVariant(const Scene& scene, const Variant& v);

// The image files of a render: `path` (oC0) and, for each extra render target the pixel shader wrote,
// path.oC1.png ... (same extension). PNG: 8-bit RGB; .pfm: float RGB.
std::vector<std::pair<std::string, std::string>> EncodeImages(const std::string& path, const vm::Target& t, std::string& error);
// All files or none: each is written to a temporary next to it, then all are renamed into place. Errors name
// the path and the reason (strerror).
bool WriteFiles(const std::vector<std::pair<std::string, std::string>>& files, std::string& error);

}  // namespace hlslc::scene

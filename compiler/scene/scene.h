// Scenes for the virtual GPU: meshes, camera, parameter binding by name, register or standard semantic,
// TOML scene files, and image output (8-bit PNG, float PFM). Composes the compiler (for .fx sources) and the VM.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vm/raster/pipeline.h"

namespace hlslc::scene {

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
};

struct TextureDesc {
  std::string name;        // a texture parameter (texture ColorMap) or a sampler (sampler2D s)
  std::string file;        // PNG, relative to the scene
  std::string procedural;  // checker | normalmap | cube | constant
  int width = 256, height = 256;
  int squares = 8;         // checker squares / bumps per side
  float bumpiness = 0.5f;
  std::array<float, 4> colorA{1, 1, 1, 1}, colorB{0.1f, 0.1f, 0.1f, 1};
  // sampler state overrides (else the effect's sampler_state, else linear filtering with wrap)
  std::string minFilter, magFilter, mipFilter, addressU, addressV;
};

bool MakeTexture(const TextureDesc& d, const std::string& baseDir, vm::Texture& t, std::string& error);

struct Scene {
  std::string effect, technique;  // .fx and technique, or:
  ShaderSource vs, ps;
  bool quad = false;              // full-screen quad with a pass-through vertex shader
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
  std::string baseDir;  // paths in the scene are relative to the scene file
};

bool LoadScene(const std::string& path, Scene& scene, std::string& error);

struct RenderResult {
  vm::Target target;
  vm::DrawStats stats;
  std::string diagnostics;  // compiler output (warnings)
};

bool Render(const Scene& scene, RenderResult& out, std::string& error);

bool WritePng(const std::string& path, const vm::Target& t, std::string& error);
bool WritePfm(const std::string& path, const vm::Target& t, std::string& error);

}  // namespace hlslc::scene

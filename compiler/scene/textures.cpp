// Textures for scenes: PNG files (libpng), procedural checker boards, normal maps from a height function,
// a direction-coloured cube map, a normalisation cube map, a pow lookup; box-filtered mip chains.
#include <fmt/format.h>
#include <png.h>

#include <cmath>
#include <cstring>

#include "compiler/scene/scene.h"

namespace hlslc::scene {

namespace {

// Box-filtered levels down to 1x1(x1): each texel the mean of the (up to) 2x2x2 texels it covers.
void BuildMips(vm::Texture& t) {
  int w = t.width, h = t.height, d = t.depth;
  while (w > 1 || h > 1 || d > 1) {
    int nw = std::max(1, w / 2), nh = std::max(1, h / 2), nd = std::max(1, d / 2);
    const std::vector<float>& src = t.mips.back();
    std::vector<float> dst(size_t(t.faces) * size_t(nd) * size_t(nw) * size_t(nh) * 4);
    auto at = [](int f, int z, int y, int x, int dd, int hh, int ww) {
      return (((size_t(f) * size_t(dd) + size_t(z)) * size_t(hh) + size_t(y)) * size_t(ww) + size_t(x)) * 4;
    };
    for (int f = 0; f < t.faces; ++f)
      for (int z = 0; z < nd; ++z)
        for (int y = 0; y < nh; ++y)
          for (int x = 0; x < nw; ++x)
            for (int c = 0; c < 4; ++c) {
              float s = 0;
              int n = 0;
              for (int dz = 0; dz < (d > 1 ? 2 : 1); ++dz)
                for (int dy = 0; dy < 2; ++dy)
                  for (int dx = 0; dx < 2; ++dx) {
                    int sx = std::min(w - 1, 2 * x + dx), sy = std::min(h - 1, 2 * y + dy), sz = std::min(d - 1, 2 * z + dz);
                    s += src[at(f, sz, sy, sx, d, h, w) + size_t(c)];
                    ++n;
                  }
              dst[at(f, z, y, x, nd, nh, nw) + size_t(c)] = s / float(n);
            }
    t.mips.push_back(std::move(dst));
    w = nw;
    h = nh;
    d = nd;
  }
}

}  // namespace

bool MakeTexture(const TextureDesc& d, vm::Texture& t, std::string& error) {
  if (!d.file.empty()) {
    const std::string& path = d.file;  // LoadScene resolved it against the scene's directory
    png_image img;
    std::memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path.c_str())) {
      error = fmt::format("cannot read texture '{}': {}", path, img.message);
      return false;
    }
    img.format = PNG_FORMAT_RGBA;
    if (img.width == 0 || img.height == 0 || img.width > unsigned(kMaxTextureSide) || img.height > unsigned(kMaxTextureSide)) {
      png_image_free(&img);
      error = fmt::format("texture '{}' is {}x{}: over the limit of {}x{}", path, img.width, img.height, kMaxTextureSide,
                          kMaxTextureSide);
      return false;
    }
    std::vector<uint8_t> px(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) {
      error = fmt::format("cannot read texture '{}': {}", path, img.message);
      return false;
    }
    t.width = int(img.width);
    t.height = int(img.height);
    t.faces = 1;
    std::vector<float> level(px.size());
    for (size_t i = 0; i < px.size(); ++i) level[i] = float(px[i]) / 255.f;
    t.mips = {std::move(level)};
    BuildMips(t);
    return true;
  }
  int w = d.width, h = d.height;
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide) {
    error = fmt::format("texture '{}': size must be from 1x1 to {}x{}", d.name, kMaxTextureSide, kMaxTextureSide);
    return false;
  }
  // a volume is a cube of at most 32 texels a side (the memory of a 256^3 one would be 256 MB)
  if (d.procedural == "volume") w = h = std::min({w, h, 32});
  t.width = w;
  t.height = h;
  t.depth = d.procedural == "volume" ? w : 1;
  t.faces = d.procedural == "cube" || d.procedural == "normalize_cube" ? 6 : 1;
  const int depth = t.depth;
  std::vector<float> level(size_t(t.faces) * size_t(depth) * size_t(w) * size_t(h) * 4);
  for (int f = 0; f < t.faces; ++f)
    for (int z = 0; z < depth; ++z)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float u = (float(x) + 0.5f) / float(w), v = (float(y) + 0.5f) / float(h);
        float r = (float(z) + 0.5f) / float(depth);
        std::array<float, 4> c{0, 0, 0, 1};
        if (d.procedural == "gradient") {
          c = {u, v, 0, 1};  // the texel centre's coordinate: bilinear filtering reproduces (u, v) inside
        } else if (d.procedural == "volume") {
          c = {u, v, r, 1};  // the same in three dimensions (trilinear)
        } else if (d.procedural == "levels") {
          c = {0, 0, 0, 1};  // level 0; level k is filled with k / 8 below
        } else if (d.procedural == "checker") {
          int cell = (int(u * float(d.squares)) + int(v * float(d.squares))) & 1;
          c = cell ? d.colorB : d.colorA;
        } else if (d.procedural == "normalmap") {
          // height = 0.5 + 0.5 sin(2 pi f u) sin(2 pi f v); normal from its gradient, encoded n * 0.5 + 0.5
          const float k = 2 * 3.14159265f * float(d.squares);
          float dhu = 0.5f * k * std::cos(k * u) * std::sin(k * v) * d.bumpiness / float(d.squares);
          float dhv = 0.5f * k * std::sin(k * u) * std::cos(k * v) * d.bumpiness / float(d.squares);
          float nx = -dhu, ny = -dhv, nz = 1, l = std::sqrt(nx * nx + ny * ny + nz * nz);
          c = {nx / l * 0.5f + 0.5f, ny / l * 0.5f + 0.5f, nz / l * 0.5f + 0.5f, 1};
        } else if (d.procedural == "cube" || d.procedural == "normalize_cube") {
          // colour = |direction| of the texel: faces +X/-X red, +Y/-Y green, +Z/-Z blue dominate
          float s = u * 2 - 1, tt = v * 2 - 1;
          float dir[3];
          switch (f) {
            case 0: dir[0] = 1, dir[1] = -tt, dir[2] = -s; break;
            case 1: dir[0] = -1, dir[1] = -tt, dir[2] = s; break;
            case 2: dir[0] = s, dir[1] = 1, dir[2] = tt; break;
            case 3: dir[0] = s, dir[1] = -1, dir[2] = -tt; break;
            case 4: dir[0] = s, dir[1] = -tt, dir[2] = 1; break;
            default: dir[0] = -s, dir[1] = -tt, dir[2] = -1; break;
          }
          float l = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
          if (d.procedural == "cube")
            c = {std::fabs(dir[0]) / l, std::fabs(dir[1]) / l, std::fabs(dir[2]) / l, 1};
          else  // the unit vector of the texel's direction, encoded n * 0.5 + 0.5 (the DX7/DX8 normalisation cube map)
            c = {dir[0] / l * 0.5f + 0.5f, dir[1] / l * 0.5f + 0.5f, dir[2] / l * 0.5f + 0.5f, 1};
        } else if (d.procedural == "pow_lut") {
          // a specular lookup: u^exponent in every channel, for the u of the texel centre (v is ignored)
          float p = std::pow(u, d.exponent);
          c = {p, p, p, 1};
        } else if (d.procedural == "constant") {
          c = d.colorA;
        } else {
          error = fmt::format("unknown procedural texture '{}' (checker, normalmap, cube, constant, normalize_cube, pow_lut, "
                              "gradient, levels, volume)", d.procedural);
          return false;
        }
        size_t at = (((size_t(f) * size_t(depth) + size_t(z)) * size_t(h) + size_t(y)) * size_t(w) + size_t(x)) * 4;
        for (int k = 0; k < 4; ++k) level[at + size_t(k)] = c[size_t(k)];
      }
  t.mips = {std::move(level)};
  BuildMips(t);
  // levels: every texel of mip level k is (k / 8, k / 8, k / 8, 1), so a sample shows the level it read
  if (d.procedural == "levels")
    for (size_t k = 0; k < t.mips.size(); ++k)
      for (size_t i = 0; i < t.mips[k].size(); ++i) t.mips[k][i] = i % 4 == 3 ? 1.f : float(k) / 8;
  return true;
}

}  // namespace hlslc::scene

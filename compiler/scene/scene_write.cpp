// Image output: 8-bit RGB PNG (libpng, to memory) and float PFM; every file of a render written all or none.
#include <fmt/format.h>
#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "compiler/scene/scene.h"

namespace hlslc::scene {

namespace {

void PngWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void PngFlush(png_structp) {}

bool EncodePng(const vm::Target& t, const std::vector<float>& rgba, std::string& out, std::string& error) {
  // RGB, as a render target is shown on screen; the alpha channel stays available through --probe and .pfm.
  std::vector<uint8_t> px(size_t(t.width) * size_t(t.height) * 3);
  for (size_t i = 0; i < size_t(t.width) * size_t(t.height); ++i)
    for (size_t c = 0; c < 3; ++c) {
      float f = rgba[i * 4 + c];
      f = std::isnan(f) ? 0 : std::clamp(f, 0.f, 1.f);
      px[i * 3 + c] = uint8_t(std::lround(f * 255));
    }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    error = "libpng failed";
    return false;
  }
  png_set_write_fn(png, &out, PngWrite, PngFlush);
  png_set_IHDR(png, info, png_uint_32(t.width), png_uint_32(t.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < t.height; ++y) png_write_row(png, px.data() + size_t(y) * size_t(t.width) * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

std::string EncodePfm(const vm::Target& t, const std::vector<float>& rgba) {
  // PF: RGB floats, bottom row first, negative scale = little endian.
  std::string data = fmt::format("PF\n{} {}\n-1.0\n", t.width, t.height);
  data.reserve(data.size() + size_t(t.width) * size_t(t.height) * 12);
  for (int y = t.height - 1; y >= 0; --y)
    for (int x = 0; x < t.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float f = rgba[(size_t(y) * size_t(t.width) + size_t(x)) * 4 + size_t(c)];
        char b[4];
        std::memcpy(b, &f, 4);
        data.append(b, 4);
      }
  return data;
}

bool EndsWith(const std::string& s, const char* suffix) {
  size_t n = std::strlen(suffix);
  return s.size() > n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> EncodeImages(const std::string& path, const vm::Target& t, std::string& error) {
  std::vector<std::pair<std::string, std::string>> files;
  bool pfm = EndsWith(path, ".pfm");
  auto encode = [&](const std::string& name, const std::vector<float>& rgba) {
    std::string data;
    if (pfm) data = EncodePfm(t, rgba);
    else if (!EncodePng(t, rgba, data, error)) return false;
    files.push_back({name, std::move(data)});
    return true;
  };
  if (!encode(path, t.rgba)) return {};
  // oC1..oC3: out.oC1.png, ...
  for (int rt = 1; rt <= 3; ++rt) {
    if (t.extra[size_t(rt - 1)].empty()) continue;
    size_t slash = path.rfind('/'), dot = path.rfind('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) dot = path.size();
    if (!encode(path.substr(0, dot) + fmt::format(".oC{}", rt) + path.substr(dot), t.extra[size_t(rt - 1)])) return {};
  }
  return files;
}

bool WriteFiles(const std::vector<std::pair<std::string, std::string>>& files, std::string& error) {
  std::vector<std::string> temps;
  auto cleanup = [&]() {
    for (const std::string& tmp : temps) std::remove(tmp.c_str());
  };
  for (const auto& [path, data] : files) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      cleanup();
      error = fmt::format("cannot write '{}': {}", path, std::strerror(EISDIR));
      return false;
    }
    std::string tmp = fmt::format("{}.hlslc-tmp{}", path, long(getpid()));
    FILE* fp = std::fopen(tmp.c_str(), "wb");
    if (!fp) {
      int e = errno;
      cleanup();
      error = fmt::format("cannot write '{}': {}", path, std::strerror(e));
      return false;
    }
    temps.push_back(tmp);
    bool ok = std::fwrite(data.data(), 1, data.size(), fp) == data.size();
    int e = errno;
    if (std::fclose(fp) != 0 && ok) {
      ok = false;
      e = errno;
    }
    if (!ok) {
      cleanup();
      error = fmt::format("cannot write '{}': {}", path, std::strerror(e));
      return false;
    }
  }
  for (size_t i = 0; i < files.size(); ++i)
    if (std::rename(temps[i].c_str(), files[i].first.c_str()) != 0) {
      int e = errno;
      for (size_t j = i; j < temps.size(); ++j) std::remove(temps[j].c_str());
      error = fmt::format("cannot write '{}': {}", files[i].first, std::strerror(e));
      return false;
    }
  return true;
}

}  // namespace hlslc::scene

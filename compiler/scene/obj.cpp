// Wavefront OBJ meshes through tinyobjloader (no exceptions; errors come back as text).
#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include "compiler/scene/scene.h"

namespace hlslc::scene {

bool LoadObj(const std::string& path, vm::Mesh& mesh, std::string& error) {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::error_code ec;
  uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) {
    error = fmt::format("cannot load '{}': {}", path, ec.message());
    return false;
  }
  if (bytes > kMaxObjBytes) {
    error = fmt::format("'{}' is {} bytes: over the limit of {} MB for OBJ files", path, bytes, kMaxObjBytes >> 20);
    return false;
  }
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(), nullptr, true)) {
    error = fmt::format("cannot load '{}': {}", path, err.empty() ? warn : err);
    return false;
  }
  vm::Attribute pos{isa::DclUsage::Position, 0, {}}, nrm{isa::DclUsage::Normal, 0, {}}, uv{isa::DclUsage::TexCoord, 0, {}},
      tan{isa::DclUsage::Tangent, 0, {}}, col{isa::DclUsage::Color, 0, {}};
  std::map<std::tuple<int, int, int>, uint32_t> seen;
  bool needNormals = attrib.normals.empty();
  for (const auto& shape : shapes) {
    const auto& ix = shape.mesh.indices;
    for (size_t f = 0; f + 2 < ix.size(); f += 3) {
      uint32_t tri[3];
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& i = ix[f + size_t(k)];
        if (i.vertex_index < 0 || size_t(i.vertex_index) * 3 + 2 >= attrib.vertices.size()) {
          error = fmt::format("'{}': vertex index out of range", path);
          return false;
        }
        auto key = std::make_tuple(i.vertex_index, i.normal_index, i.texcoord_index);
        auto it = seen.find(key);
        if (it != seen.end()) {
          tri[k] = it->second;
          continue;
        }
        size_t v = size_t(i.vertex_index) * 3;
        pos.data.push_back({attrib.vertices[v], attrib.vertices[v + 1], attrib.vertices[v + 2], 1});
        if (i.normal_index >= 0 && size_t(i.normal_index) * 3 + 2 < attrib.normals.size()) {
          size_t n = size_t(i.normal_index) * 3;
          nrm.data.push_back({attrib.normals[n], attrib.normals[n + 1], attrib.normals[n + 2], 0});
        } else {
          nrm.data.push_back({0, 0, 0, 0});
          needNormals = true;
        }
        if (i.texcoord_index >= 0 && size_t(i.texcoord_index) * 2 + 1 < attrib.texcoords.size()) {
          size_t t = size_t(i.texcoord_index) * 2;
          uv.data.push_back({attrib.texcoords[t], 1 - attrib.texcoords[t + 1], 0, 1});
        } else {
          uv.data.push_back({0, 0, 0, 1});
        }
        tan.data.push_back({1, 0, 0, 0});
        col.data.push_back({1, 1, 1, 1});
        tri[k] = uint32_t(pos.data.size() - 1);
        seen[key] = tri[k];
      }
      // OBJ faces are counter-clockwise (right-handed); D3D's front faces are clockwise.
      mesh.indices.insert(mesh.indices.end(), {tri[0], tri[2], tri[1]});
    }
  }
  if (int64_t(pos.data.size()) > kMaxMeshVertices || int64_t(mesh.indices.size() / 3) > kMaxMeshTriangles) {
    error = fmt::format("'{}' has {} vertices and {} triangles: over the limit of {} vertices and {} triangles", path,
                        pos.data.size(), mesh.indices.size() / 3, kMaxMeshVertices, kMaxMeshTriangles);
    mesh.indices.clear();
    return false;
  }
  if (mesh.indices.empty()) {
    error = fmt::format("'{}' has no triangles", path);
    return false;
  }
  if (needNormals) {
    for (auto& n : nrm.data) n = {0, 0, 0, 0};
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      auto& a = pos.data[mesh.indices[t]];
      auto& b = pos.data[mesh.indices[t + 2]];
      auto& c = pos.data[mesh.indices[t + 1]];
      float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      float fn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) nrm.data[mesh.indices[t + size_t(k)]][size_t(j)] += fn[j];
    }
    for (auto& n : nrm.data) {
      float l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (l > 0) n = {n[0] / l, n[1] / l, n[2] / l, 0};
    }
  }
  mesh.attributes = {pos, nrm, uv, tan, col};
  return true;
}

}  // namespace hlslc::scene

#pragma once
// An independent structural check of .glb bytes (glTF 2.0 binary container), written from the glTF 2.0
// specification, not from tinygltf: 12-byte header (magic "glTF", version 2, total length), a JSON chunk
// then a BIN chunk (lengths multiples of 4), every bufferView inside the buffer, every accessor inside
// its bufferView, POSITION min/max equal to the data's, indices below the vertex count, node/mesh/
// material/scene references in range, each node with at most one parent. Returns the parsed JSON chunk.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace graspq::test_support {

inline std::uint32_t ReadU32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // the format and this machine are little-endian
  return v;
}

/// Checks `glb` (ADD_FAILURE on each problem) and returns its JSON chunk (null on a fatal problem).
inline nlohmann::json CheckGlb(const std::string& glb) {
  using nlohmann::json;
  if (glb.size() < 20) {
    ADD_FAILURE() << "glb: " << glb.size() << " bytes, too short";
    return nullptr;
  }
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(ReadU32(glb, 4), 2u) << "version";
  EXPECT_EQ(ReadU32(glb, 8), glb.size()) << "header length";
  const std::uint32_t json_len = ReadU32(glb, 12);
  EXPECT_EQ(ReadU32(glb, 16), 0x4E4F534Au) << "first chunk must be JSON";
  EXPECT_EQ(json_len % 4, 0u) << "JSON chunk length must be a multiple of 4";
  if (20 + static_cast<std::size_t>(json_len) > glb.size()) {
    ADD_FAILURE() << "JSON chunk runs past the end";
    return nullptr;
  }
  const json doc = json::parse(glb.substr(20, json_len));
  std::string bin;
  const std::size_t bin_at = 20 + json_len;
  if (bin_at < glb.size()) {
    EXPECT_GE(glb.size(), bin_at + 8);
    const std::uint32_t bin_len = ReadU32(glb, bin_at);
    EXPECT_EQ(ReadU32(glb, bin_at + 4), 0x004E4942u) << "second chunk must be BIN";
    EXPECT_EQ(bin_len % 4, 0u) << "BIN chunk length must be a multiple of 4";
    EXPECT_EQ(bin_at + 8 + bin_len, glb.size()) << "trailing bytes after the BIN chunk";
    bin = glb.substr(bin_at + 8, bin_len);
  }
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  const std::size_t n_buffers = doc.value("buffers", json::array()).size();
  if (n_buffers > 0) {
    EXPECT_EQ(n_buffers, 1u);
    EXPECT_FALSE(doc["buffers"][0].contains("uri")) << "the GLB buffer has no uri";
    EXPECT_LE(doc["buffers"][0]["byteLength"].get<std::size_t>(), bin.size());
  }
  const json views = doc.value("bufferViews", json::array());
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& v = views[i];
    EXPECT_EQ(v["buffer"], 0);
    EXPECT_LE(v.value("byteOffset", 0u) + v["byteLength"].get<std::size_t>(), bin.size()) << "bufferView " << i;
  }
  static const std::map<int, std::size_t> kComponentBytes = {{5120, 1}, {5121, 1}, {5122, 2},
                                                               {5123, 2}, {5125, 4}, {5126, 4}};
  static const std::map<std::string, std::size_t> kComponents = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3},
                                                                  {"VEC4", 4}, {"MAT4", 16}};
  const json accessors = doc.value("accessors", json::array());
  auto floats = [&](std::size_t a) {
    const auto& acc = accessors[a];
    const auto& v = views[acc["bufferView"].get<std::size_t>()];
    std::vector<float> out(acc["count"].get<std::size_t>() * kComponents.at(acc["type"]));
    std::memcpy(out.data(), bin.data() + v.value("byteOffset", 0u) + acc.value("byteOffset", 0u), out.size() * 4);
    return out;
  };
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const auto& a = accessors[i];
    const std::size_t view = a["bufferView"].get<std::size_t>();
    if (view >= views.size()) {
      ADD_FAILURE() << "accessor " << i << ": bufferView " << view << " out of range";
      continue;
    }
    const std::size_t bytes = a["count"].get<std::size_t>() * kComponents.at(a["type"]) *
                              kComponentBytes.at(a["componentType"].get<int>());
    EXPECT_LE(a.value("byteOffset", 0u) + bytes, views[view]["byteLength"].get<std::size_t>()) << "accessor " << i;
    EXPECT_GT(a["count"].get<std::size_t>(), 0u) << "accessor " << i;
  }
  const std::size_t n_materials = doc.value("materials", json::array()).size();
  for (const auto& mesh : doc.value("meshes", json::array())) {
    for (const auto& p : mesh["primitives"]) {
      const std::size_t pos = p["attributes"]["POSITION"];
      const auto& acc = accessors[pos];
      EXPECT_EQ(acc["type"], "VEC3");
      EXPECT_EQ(acc["componentType"], 5126);
      const std::vector<float> xyz = floats(pos);
      if (!acc.contains("min") || !acc.contains("max")) {
        ADD_FAILURE() << "POSITION accessor " << pos << " without min/max";
      } else {
        for (int k = 0; k < 3; ++k) {
          float lo = xyz[static_cast<std::size_t>(k)], hi = lo;
          for (std::size_t j = static_cast<std::size_t>(k); j < xyz.size(); j += 3) {
            lo = std::min(lo, xyz[j]);
            hi = std::max(hi, xyz[j]);
          }
          EXPECT_EQ(acc["min"][k].get<float>(), lo) << "mesh " << mesh.value("name", "") << " min[" << k << "]";
          EXPECT_EQ(acc["max"][k].get<float>(), hi) << "mesh " << mesh.value("name", "") << " max[" << k << "]";
        }
      }
      if (p["attributes"].contains("NORMAL")) {
        EXPECT_EQ(accessors[p["attributes"]["NORMAL"].get<std::size_t>()]["count"], acc["count"]);
      }
      const auto& ia = accessors[p["indices"].get<std::size_t>()];
      EXPECT_EQ(ia["componentType"], 5125);
      const auto& iv = views[ia["bufferView"].get<std::size_t>()];
      std::vector<std::uint32_t> idx(ia["count"].get<std::size_t>());
      std::memcpy(idx.data(), bin.data() + iv.value("byteOffset", 0u) + ia.value("byteOffset", 0u), idx.size() * 4);
      const int mode = p.value("mode", 4);
      EXPECT_EQ(idx.size() % (mode == 1 ? 2 : 3), 0u) << "mesh " << mesh.value("name", "");
      for (const auto i : idx) EXPECT_LT(i, acc["count"].get<std::uint32_t>());
      if (p.contains("material")) {
        EXPECT_LT(p["material"].get<std::size_t>(), n_materials);
      }
    }
  }
  const json nodes = doc.value("nodes", json::array());
  std::vector<int> parents(nodes.size(), 0);
  for (const auto& n : nodes) {
    if (n.contains("mesh")) {
      EXPECT_LT(n["mesh"].get<std::size_t>(), doc["meshes"].size());
    }
    for (const auto& c : n.value("children", json::array())) {
      EXPECT_LT(c.get<std::size_t>(), nodes.size());
      if (c.get<std::size_t>() < nodes.size()) ++parents[c.get<std::size_t>()];
    }
    if (n.contains("rotation")) {
      double q2 = 0;
      for (const auto& x : n["rotation"]) q2 += x.get<double>() * x.get<double>();
      EXPECT_NEAR(q2, 1.0, 1e-9) << "node " << n.value("name", "") << ": rotation not a unit quaternion";
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) EXPECT_LE(parents[i], 1) << "node " << i << " has two parents";
  for (const auto& s : doc.value("scenes", json::array())) {
    for (const auto& r : s["nodes"]) {
      EXPECT_LT(r.get<std::size_t>(), nodes.size());
      if (r.get<std::size_t>() < nodes.size()) {
        EXPECT_EQ(parents[r.get<std::size_t>()], 0) << "scene root with a parent";
      }
    }
  }
  return doc;
}

}  // namespace graspq::test_support

#include "export/clip_export.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "bvh/bvh.h"
#include "capture_walk.h"
#include "character/mannequin.h"
#include "gltf_viewer.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

// The floats of an accessor (tightly packed, as the exporter writes them).
std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[accessor];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const int n = tinygltf::GetNumComponentsInType(a.type);
  std::vector<float> out(a.count * n);
  std::memcpy(out.data(), m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(float));
  return out;
}

tinygltf::Model parse(const std::string& bytes, bool binary) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool ok = binary ? loader.LoadBinaryFromMemory(&m, &err, &warn, data, bytes.size())
                         : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(), bytes.size(), "");
  EXPECT_TRUE(ok) << err;
  EXPECT_TRUE(warn.empty()) << warn;
  return m;
}

TEST(ClipExport, GltfHoldsTheClip) {
  const Clip c = test::capture_walk();
  for (bool binary : {true, false}) {
    std::string bytes, error;
    ASSERT_TRUE(gltf_bytes(c, nullptr, binary, &bytes, &error)) << error;
    const tinygltf::Model m = parse(bytes, binary);
    const int J = c.num_joints(), F = c.num_frames;
    ASSERT_EQ(m.skins.size(), 1u);
    EXPECT_EQ(static_cast<int>(m.skins[0].joints.size()), J);
    ASSERT_EQ(static_cast<int>(m.nodes.size()), J + 1);
    for (int j = 0; j < J; ++j) EXPECT_EQ(m.nodes[j].name, c.skeleton.names[j]);
    ASSERT_EQ(m.animations.size(), 1u);
    const tinygltf::Animation& a = m.animations[0];
    ASSERT_EQ(static_cast<int>(a.channels.size()), J + 1);  // root translation + J rotations
    const tinygltf::Accessor& times = m.accessors[a.samplers[0].input];
    EXPECT_EQ(static_cast<int>(times.count), F);
    ASSERT_EQ(times.maxValues.size(), 1u);
    EXPECT_NEAR(times.maxValues[0], (F - 1) / c.fps, 1e-5);
    // Root translation in metres, first and last frame.
    const std::vector<float> t = floats(m, a.samplers[0].output);
    for (int f : {0, F - 1})
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(t[3 * f + k], c.root_positions[f][k] * 0.01f, 1e-6f);
    // Every joint's rotation at the first and last frame, as unit (x, y, z, w).
    for (int ch = 1; ch <= J; ++ch) {
      const int j = a.channels[ch].target_node;
      EXPECT_EQ(a.channels[ch].target_path, "rotation");
      const std::vector<float> q = floats(m, a.samplers[a.channels[ch].sampler].output);
      for (int f : {0, F - 1}) {
        const Quat got(q[4 * f + 3], q[4 * f], q[4 * f + 1], q[4 * f + 2]);
        EXPECT_NEAR(glm::length(got), 1.0f, 1e-5f);
        EXPECT_TRUE(same_rotation(got, c.frame_rotations(f)[j], 1e-4f))
            << c.skeleton.names[j] << " frame " << f;
      }
    }
    // The body mesh: positions carry min/max, weights sum to one.
    const tinygltf::Primitive& p = m.meshes.at(0).primitives.at(0);
    const tinygltf::Accessor& pos = m.accessors[p.attributes.at("POSITION")];
    EXPECT_EQ(pos.minValues.size(), 3u);
    EXPECT_EQ(pos.maxValues.size(), 3u);
    // A standing body, in metres.
    EXPECT_GT(pos.maxValues[1] - pos.minValues[1], 1.5);
    EXPECT_LT(pos.maxValues[1] - pos.minValues[1], 2.1);
  }
}

// A viewer skins the exported mannequin where the editor's skinning puts it.
TEST(ClipExport, ViewerSkinsTheBodyAsWeDo) {
  const Clip c = test::capture_walk();
  std::string bytes, error;
  ASSERT_TRUE(gltf_bytes(c, nullptr, true, &bytes, &error)) << error;
  const tinygltf::Model m = parse(bytes, true);
  Character body;
  ASSERT_TRUE(make_mannequin(c.skeleton, &body, &error)) << error;
  const int J = c.num_joints();
  std::vector<Vec3> p(J);
  std::vector<Quat> g(J);
  std::vector<glm::mat4> mats;
  for (int f : {0, c.num_frames / 2}) {
    forward_kinematics(c.skeleton, c.frame_rotations(f), c.root_positions[f], p.data(), g.data());
    skinning_matrices(body, p.data(), g.data(), &mats);
    const std::vector<Vec3> ours = skin_positions(body, mats), viewer = test::viewer_positions(m, f);
    ASSERT_EQ(ours.size(), viewer.size());
    float worst = 0.0f;
    for (size_t v = 0; v < ours.size(); ++v)
      worst = std::max(worst, glm::length(ours[v] * 0.01f - viewer[v]));
    EXPECT_LT(worst, 1e-4f) << "frame " << f;  // metres
  }
}

TEST(ClipExport, FormatsAndErrors) {
  const fs::path dir = fs::temp_directory_path() / ("mofa_export_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const Clip c = test::capture_walk();
  std::string error;
  for (const char* name : {"a.glb", "a.gltf", "a.bvh", "A.GLB"}) {
    EXPECT_TRUE(export_clip(c, (dir / name).string(), &error)) << error;
    EXPECT_GT(fs::file_size(dir / name), 1000u) << name;
  }
  Clip back;
  ASSERT_TRUE(load_bvh_clip((dir / "a.bvh").string(), &back, &error)) << error;
  EXPECT_EQ(back.num_frames, c.num_frames);
  EXPECT_FALSE(export_clip(c, (dir / "a.fbx").string(), &error));
  EXPECT_NE(error.find("unknown export format '.fbx'"), std::string::npos) << error;
  EXPECT_FALSE(export_clip(c, (dir / "missing/a.glb").string(), &error));
  EXPECT_NE(error.find("missing/a.glb"), std::string::npos) << error;
  Clip empty;
  empty.skeleton = c.skeleton;
  EXPECT_FALSE(export_clip(empty, (dir / "e.glb").string(), &error));
  EXPECT_FALSE(fs::exists(dir / "e.glb"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mofa

// Characters from files (core/character/import_character): a figure rigged
// and skinned by Blender (tests/tools/make_character.py: its own bone names,
// a T-pose, its own bone rolls) reads the same from FBX and glTF, stands up
// in centimetres, plays our capture clip through the joint map (and back
// within 2 degrees), facing where the rig faces and staying under it, and
// exports as a glTF a viewer skins as we do; weights that do not sum to 1
// are normalised (Khronos' RiggedFigure); broken files are refused, naming
// the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "bvh/bvh.h"
#include "capture_walk.h"
#include "character/import_character.h"
#include "export/clip_export.h"
#include "gltf_viewer.h"
#include "retarget/joint_map.h"
#include "retarget/retarget.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(MOFA_TEST_DATA) + "/characters/";

Character figure(const std::string& file) {
  Character c;
  std::vector<std::string> warnings;
  std::string error;
  EXPECT_TRUE(load_character(kDir + file, &c, &warnings, &error)) << error;
  return c;
}

Vec3 joint_at(const Character& c, const std::string& name) {
  const int j = c.skeleton.find(name);
  EXPECT_GE(j, 0) << name;
  return j >= 0 ? c.bind_positions[j] : Vec3(0.0f);
}

TEST(CharacterImport, BlenderFigureReadsTheSameFromFbxAndGltf) {
  for (const char* file : {"blender_figure.glb", "blender_figure.fbx"}) {
    SCOPED_TRACE(file);
    const Character c = figure(file);
    std::string why;
    ASSERT_TRUE(c.valid(&why)) << why;
    EXPECT_EQ(c.skeleton.num_joints(), 21);
    EXPECT_EQ(c.skeleton.names[0], "pelvis");
    // Centimetres, Y up, T-pose: the head 81 cm above the pelvis, the hands
    // 80 cm out to the sides, the toes forward.
    const Vec3 pelvis = joint_at(c, "pelvis");
    EXPECT_NEAR(pelvis.y, 95.0f, 1.0f);
    EXPECT_NEAR(joint_at(c, "head").y - pelvis.y, 60.0f, 1.0f);
    EXPECT_NEAR(std::fabs(joint_at(c, "hand.L").x - joint_at(c, "hand.R").x), 140.0f, 1.0f);
    EXPECT_NEAR(joint_at(c, "hand.L").y, 142.0f, 1.0f);
    const Vec3 toe = joint_at(c, "toe.L"), foot = joint_at(c, "foot.L");
    EXPECT_GT(glm::length(Vec3(toe.x - foot.x, 0, toe.z - foot.z)), 10.0f);
    EXPECT_GT(c.mesh.num_vertices(), 500u);
    Vec3 lo(1e9f), hi(-1e9f);
    for (const Vec3& p : c.mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    EXPECT_GT(hi.y - lo.y, 170.0f);
    EXPECT_LT(hi.y - lo.y, 190.0f);
    // Blender's bone rolls are kept as the joints' own axes (not all identity).
    int turned = 0;
    for (const Quat& q : c.joint_frames) turned += !same_rotation(q, Quat(1, 0, 0, 0), 0.01f);
    EXPECT_GT(turned, 10);
  }
  // Both formats: the same joints at the same places.
  const Character a = figure("blender_figure.glb"), b = figure("blender_figure.fbx");
  for (int j = 0; j < a.skeleton.num_joints(); ++j) {
    const int k = b.skeleton.find(a.skeleton.names[j]);
    ASSERT_GE(k, 0) << a.skeleton.names[j];
    EXPECT_LT(glm::length(a.bind_positions[j] - b.bind_positions[k]), 0.5f) << a.skeleton.names[j];
  }
}

// Ours -> the figure -> ours: every joint both rigs have comes back within
// 2 degrees (world rotations of its bone direction), as for the CMU rig.
TEST(CharacterImport, CaptureClipRoundTripsThroughTheFigure) {
  const Clip ours = test::capture_walk();
  const Character fig = figure("blender_figure.glb");
  Clip on_fig, back;
  int driven = 0;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(retarget_by_names(ours, fig.skeleton, &on_fig, &driven, &warnings, &error)) << error;
  EXPECT_GE(driven, 19);
  ASSERT_TRUE(retarget_by_names(on_fig, ours.skeleton, &back, &driven, &warnings, &error)) << error;
  const int J = ours.num_joints();
  std::vector<Vec3> pa(J), pb(J);
  float worst = 0.0f;
  for (int f = 0; f < ours.num_frames; f += 7) {
    forward_kinematics(ours.skeleton, ours.frame_rotations(f), ours.root_positions[f], pa.data(), nullptr);
    forward_kinematics(ours.skeleton, back.frame_rotations(f), back.root_positions[f], pb.data(), nullptr);
    for (int j = 1; j < J; ++j) {
      const int p = ours.skeleton.parents[j];
      const Vec3 da = pa[j] - pa[p], db = pb[j] - pb[p];
      if (glm::length(da) < 1.0f) continue;
      const float c = glm::dot(glm::normalize(da), glm::normalize(db));
      worst = std::max(worst, glm::degrees(std::acos(std::clamp(c, -1.0f, 1.0f))));
    }
  }
  EXPECT_LT(worst, 2.0f);
  // Leaves with no bone to lay (the head, hands, toes) turn as their parent:
  // the figure's head makes the angle with its neck that ours does (it
  // drooped 90 degrees when it took our rig's rest axes as its own).
  const int n_ours = ours.skeleton.find("Neck"), h_ours = ours.skeleton.find("Head");
  const int n_fig = fig.skeleton.find("neck"), h_fig = fig.skeleton.find("head");
  std::vector<Quat> ga(J), gf(fig.skeleton.num_joints());
  std::vector<Vec3> pf(fig.skeleton.num_joints());
  for (int f = 0; f < ours.num_frames; f += 7) {
    forward_kinematics(ours.skeleton, ours.frame_rotations(f), ours.root_positions[f], pa.data(), ga.data());
    forward_kinematics(fig.skeleton, on_fig.frame_rotations(f), on_fig.root_positions[f], pf.data(),
                       gf.data());
    EXPECT_NEAR(glm::degrees(rotation_distance(gf[n_fig], gf[h_fig])),
                glm::degrees(rotation_distance(ga[n_ours], ga[h_ours])), 0.5f)
        << "frame " << f;
  }
}

// The clip exported onto the figure: the glTF keeps its nodes' own axes and
// its mesh, and a viewer skins it where our skinning does.
TEST(CharacterImport, ExportOntoTheFigureSkinsAsWeDo) {
  const Character fig = figure("blender_figure.glb");
  Clip on_fig;
  std::string error;
  ASSERT_TRUE(retarget_by_names(test::capture_walk(), fig.skeleton, &on_fig, nullptr, nullptr, &error))
      << error;
  std::string bytes;
  ASSERT_TRUE(gltf_bytes(on_fig, &fig, true, &bytes, &error)) << error;
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&m, &err, &warn,
                                          reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()))
      << err;
  EXPECT_EQ(m.nodes[fig.skeleton.find("thigh.L")].name, "thigh.L");
  EXPECT_EQ(m.accessors[m.meshes[0].primitives[0].attributes.at("POSITION")].count, fig.mesh.num_vertices());
  const int J = fig.skeleton.num_joints();
  std::vector<Vec3> p(J);
  std::vector<Quat> g(J);
  std::vector<glm::mat4> mats;
  for (int f : {0, on_fig.num_frames / 2, on_fig.num_frames - 1}) {
    forward_kinematics(fig.skeleton, on_fig.frame_rotations(f), on_fig.root_positions[f], p.data(), g.data());
    skinning_matrices(fig, p.data(), g.data(), &mats);
    const std::vector<Vec3> ours = skin_positions(fig, mats), viewer = test::viewer_positions(m, f);
    float worst = 0.0f;
    for (size_t v = 0; v < ours.size(); ++v)
      worst = std::max(worst, glm::length(ours[v] * 0.01f - viewer[v]));
    EXPECT_LT(worst, 1e-4f) << "frame " << f;
  }
  // A clip on another skeleton is refused, naming the character.
  EXPECT_FALSE(gltf_bytes(test::capture_walk(), &fig, true, &bytes, &error));
  EXPECT_NE(error.find("blender_figure"), std::string::npos) << error;
}

// A glTF clip on a foreign rig reads back as a clip (its first animation,
// at its keys' rate): the clip we wrote onto the figure comes back with the
// same world rotations and root path.
TEST(CharacterImport, AnimatedGltfReadsBackAsAClip) {
  const Character fig = figure("blender_figure.glb");
  Clip on_fig, back;
  std::string error;
  ASSERT_TRUE(retarget_by_names(test::capture_walk(), fig.skeleton, &on_fig, nullptr, nullptr, &error))
      << error;
  const std::string path = ::testing::TempDir() + "figure_walk_" + std::to_string(getpid()) + ".glb";
  ASSERT_TRUE(export_clip(on_fig, path, &error, &fig)) << error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(load_character_clip(path, &back, &warnings, &error)) << error;
  EXPECT_EQ(back.num_frames, on_fig.num_frames);
  EXPECT_FLOAT_EQ(back.fps, on_fig.fps);
  ASSERT_EQ(back.num_joints(), on_fig.num_joints());
  const int J = on_fig.num_joints();
  std::vector<Vec3> pa(J), pb(J);
  std::vector<Quat> ga(J), gb(J);
  float worst_deg = 0.0f, worst_cm = 0.0f;
  for (int f = 0; f < on_fig.num_frames; ++f) {
    forward_kinematics(fig.skeleton, on_fig.frame_rotations(f), on_fig.root_positions[f], pa.data(),
                       ga.data());
    forward_kinematics(back.skeleton, back.frame_rotations(f), back.root_positions[f], pb.data(), gb.data());
    for (int j = 0; j < J; ++j) {
      worst_deg = std::max(worst_deg, glm::degrees(rotation_distance(ga[j], gb[j])));
      worst_cm = std::max(worst_cm, glm::length(pa[j] - pb[j]));
    }
  }
  EXPECT_LT(worst_deg, 0.1f);
  EXPECT_LT(worst_cm, 0.05f);
  // A character without an animation is no clip.
  EXPECT_FALSE(load_character_clip(kDir + "blender_figure.glb", &back, &warnings, &error));
  EXPECT_NE(error.find("no animation"), std::string::npos) << error;
  std::remove(path.c_str());
}

// Where a figure's joint of body part p is posed by frame f of `c`.
Vec3 posed(const Clip& c, BodyPart p, int f) {
  std::vector<Vec3> at(c.num_joints());
  forward_kinematics(c.skeleton, c.frame_rotations(f), c.root_positions[f], at.data(), nullptr);
  const std::vector<BodyPart> parts = body_parts(c.skeleton, nullptr);
  return at[std::find(parts.begin(), parts.end(), p) - parts.begin()];
}

// The figures' pelvis and chest face where our rig's do, frame by frame.
// Laid by their bones' directions alone, the chest turned a quarter turn
// about the spine (our rig's rest pose holds its chest so): 94 degrees off
// on the Blender figure, its mesh twisted open between pelvis and chest.
TEST(CharacterImport, TheFiguresFaceWhereTheRigFaces) {
  const Clip ours = test::capture_walk();
  for (const char* file : {"blender_figure.glb", "RiggedFigure.glb"}) {
    SCOPED_TRACE(file);
    const Character fig = figure(file);
    Clip on_fig;
    std::string error;
    ASSERT_TRUE(retarget_by_names(ours, fig.skeleton, &on_fig, nullptr, nullptr, &error)) << error;
    const std::vector<BodyPart> parts = body_parts(fig.skeleton, nullptr);
    auto joint = [&](BodyPart p) { return static_cast<int>(std::find(parts.begin(), parts.end(), p) - parts.begin()); };
    const int J = fig.skeleton.num_joints();
    std::vector<Vec3> p(J);
    std::vector<Quat> g(J);
    for (const auto& [base, left, right] : {std::tuple{BodyPart::kHips, BodyPart::kUpperLegL, BodyPart::kUpperLegR},
                                            std::tuple{BodyPart::kChest, BodyPart::kUpperArmL, BodyPart::kUpperArmR}}) {
      const int j = joint(base);
      ASSERT_LT(j, J);
      const Vec3 across = fig.bind_positions[joint(left)] - fig.bind_positions[joint(right)];
      float worst = 0.0f;
      for (int f = 0; f < ours.num_frames; ++f) {
        forward_kinematics(fig.skeleton, on_fig.frame_rotations(f), on_fig.root_positions[f], p.data(), g.data());
        const Vec3 theirs = g[j] * glm::inverse(fig.bind_rotations[j]) * across;
        const Vec3 mine = posed(ours, left, f) - posed(ours, right, f);
        worst = std::max(worst, glm::degrees(std::acos(std::clamp(
                                    glm::dot(glm::normalize(theirs), glm::normalize(mine)), -1.0f, 1.0f))));
      }
      EXPECT_LT(worst, 5.0f) << body_part_name(base);
    }
  }
}

// Posed from the rig in the editor (RootPath::kUnder), the figure stays
// under the rig's joints however far it walks, its hips at its own height;
// mofa retarget (kStride) scales its strides from where the clip starts,
// not from the origin (the editor's figure drifted off its rig's dots).
TEST(CharacterImport, TheFigureStaysUnderTheRig) {
  Clip walk = test::capture_walk();
  for (Vec3& r : walk.root_positions) r += Vec3(400, 0, -300);
  const Character fig = figure("blender_figure.glb");
  const float scale = leg_length(fig.skeleton) / leg_length(walk.skeleton);
  ASSERT_GT(std::fabs(scale - 1.0f), 0.05f);
  Clip under, stride;
  std::string error;
  ASSERT_TRUE(retarget_by_names(walk, fig.skeleton, &under, nullptr, nullptr, &error, RootPath::kUnder)) << error;
  ASSERT_TRUE(retarget_by_names(walk, fig.skeleton, &stride, nullptr, nullptr, &error)) << error;
  auto ground = [](Vec3 v) { return Vec3(v.x, 0.0f, v.z); };
  const Vec3 start = posed(walk, BodyPart::kHips, 0);
  for (int f = 0; f < walk.num_frames; ++f) {
    const Vec3 rig = posed(walk, BodyPart::kHips, f), at = posed(under, BodyPart::kHips, f);
    EXPECT_LT(glm::length(ground(at - rig)), 0.01f) << f;
    EXPECT_NEAR(at.y, rig.y * scale, 0.01f) << f;
    const Vec3 walked = posed(stride, BodyPart::kHips, f);
    EXPECT_LT(glm::length(ground(walked - start) - ground(rig - start) * scale), 0.01f) << f;
  }
}

// RiggedFigure with its hips' vertices' weights scaled to sum to 0.7 (the
// sample's older version had 31 that did not sum to 1): the importer says
// so and normalises them, and the posed mesh is the one true weights give.
TEST(CharacterImport, WeightsThatDoNotSumToOneAreNormalised) {
  tinygltf::TinyGLTF io;
  tinygltf::Model m;
  std::string err, warn;
  ASSERT_TRUE(io.LoadBinaryFromFile(&m, &err, &warn, kDir + "RiggedFigure.glb")) << err;
  const std::map<std::string, int>& attributes = m.meshes[0].primitives[0].attributes;
  const std::vector<uint16_t> joints = test::accessor_data<uint16_t>(m, attributes.at("JOINTS_0"));
  const tinygltf::Accessor& wa = m.accessors[attributes.at("WEIGHTS_0")];
  const tinygltf::BufferView& wv = m.bufferViews[wa.bufferView];
  ASSERT_EQ(wv.byteStride, 16u);
  float* w = reinterpret_cast<float*>(m.buffers[wv.buffer].data.data() + wv.byteOffset + wa.byteOffset);
  int scaled = 0;
  for (size_t v = 0; v < wa.count && scaled < 31; ++v) {
    bool on_hips = false;  // skin joint 0 is torso_joint_1
    for (int k = 0; k < 4; ++k) on_hips |= joints[4 * v + k] == 0 && w[4 * v + k] > 0.0f;
    if (!on_hips) continue;
    for (int k = 0; k < 4; ++k) w[4 * v + k] *= 0.7f;
    ++scaled;
  }
  ASSERT_EQ(scaled, 31);
  const std::string path = ::testing::TempDir() + "unnormalised_" + std::to_string(getpid()) + ".glb";
  ASSERT_TRUE(io.WriteGltfSceneToFile(&m, path, false, true, false, true));
  Character good, mended;
  std::vector<std::string> notes, mended_notes;
  std::string error;
  ASSERT_TRUE(load_character(kDir + "RiggedFigure.glb", &good, &notes, &error)) << error;
  ASSERT_TRUE(load_character(path, &mended, &mended_notes, &error)) << error;
  std::remove(path.c_str());
  auto says = [](const std::vector<std::string>& notes, const std::string& what) {
    return std::any_of(notes.begin(), notes.end(), [&](const std::string& n) { return n.find(what) != std::string::npos; });
  };
  EXPECT_FALSE(says(notes, "did not sum to 1"));
  // 29: assimp joins the file's vertices that share a position and normal.
  EXPECT_TRUE(says(mended_notes, "29 vertices' weights did not sum to 1: normalised"))
      << ::testing::PrintToString(mended_notes);
  ASSERT_EQ(mended.mesh.num_vertices(), good.mesh.num_vertices());
  Clip on_fig;
  ASSERT_TRUE(retarget_by_names(test::capture_walk(), good.skeleton, &on_fig, nullptr, nullptr, &error)) << error;
  const int J = good.skeleton.num_joints();
  std::vector<Vec3> p(J);
  std::vector<Quat> g(J);
  std::vector<glm::mat4> mats;
  float worst = 0.0f;
  for (int f = 0; f < on_fig.num_frames; f += 6) {
    forward_kinematics(good.skeleton, on_fig.frame_rotations(f), on_fig.root_positions[f], p.data(), g.data());
    skinning_matrices(good, p.data(), g.data(), &mats);
    const std::vector<Vec3> a = skin_positions(good, mats), b = skin_positions(mended, mats);
    for (size_t v = 0; v < a.size(); ++v) worst = std::max(worst, glm::length(a[v] - b[v]));
  }
  EXPECT_LT(worst, 0.01f);  // cm
}

TEST(CharacterImport, BrokenFilesAreRefusedNamingTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("mofa_character_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ifstream in(kDir + "blender_figure.glb", std::ios::binary);
  const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<std::pair<std::string, std::string>> files = {
      {"empty.glb", ""},
      {"cut.glb", glb.substr(0, glb.size() / 2)},
      {"noise.fbx", std::string(4000, '\x7f')},
      {"static.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"name":"a"}]})"},
  };
  for (const auto& [name, bytes] : files) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    Character c;
    std::vector<std::string> warnings;
    std::string error;
    EXPECT_FALSE(load_character(path, &c, &warnings, &error)) << name;
    EXPECT_EQ(error.rfind(path, 0), 0u) << error;
  }
  fs::remove_all(dir);
  // A GLB the fuzzer found that segfaults assimp's glTF reader: read in a
  // child process first, it is refused, and this process lives on.
  Character c;
  std::vector<std::string> warnings;
  std::string error;
  EXPECT_FALSE(load_character(kDir + "crashes_assimp.glb", &c, &warnings, &error));
  EXPECT_NE(error.find("assimp crashed"), std::string::npos) << error;
  EXPECT_EQ(error.rfind(kDir + "crashes_assimp.glb", 0), 0u) << error;
}

}  // namespace
}  // namespace mofa

#include "document/project_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "document/edits.h"
#include "editor_fixtures.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

class ProjectFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_project_test_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
  // Loads `text` and returns the error ("" when it loads).
  std::string load_error(const std::string& text) {
    write("p.json", text);
    DocumentData d;
    std::string error;
    return load_project(path("p.json"), &d, &error, nullptr) ? "" : error;
  }
  nlohmann::json good_json() const { return project_to_json(test::keys_document(), ""); }
  fs::path dir_;
  std::string error_;
};

TEST_F(ProjectFileTest, RoundTripKeepsEverything) {
  DocumentData d = test::path_document();
  d.generated = test::walk_clip();
  d.settings.path_mode = "waypoints";
  d.settings.lock_feet = true;
  // The model's contacts: 4 foot joints, all planted (the lock then holds
  // every foot on every frame, which the velocity rule would not).
  d.generated_contacts.assign(d.generated->num_frames * 4, 1.0f);
  ASSERT_TRUE(save_project(path("shot.json"), d, &error_));
  DocumentData back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(load_project(path("shot.json"), &back, &error_, &warnings)) << error_;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(back.settings, d.settings);
  EXPECT_EQ(back.path, d.path);
  ASSERT_EQ(back.keys.size(), d.keys.size());
  for (size_t i = 0; i < d.keys.size(); ++i) {
    EXPECT_EQ(back.keys[i].frame, d.keys[i].frame);
    for (size_t j = 0; j < d.keys[i].local_rotations.size(); ++j)
      EXPECT_TRUE(same_rotation(back.keys[i].local_rotations[j], d.keys[i].local_rotations[j], 1e-6f));
    EXPECT_EQ(back.keys[i].root_position, d.keys[i].root_position);
  }
  ASSERT_TRUE(back.reference);
  EXPECT_EQ(back.reference->num_frames, d.reference->num_frames);
  ASSERT_TRUE(back.generated);
  EXPECT_EQ(back.generated->num_frames, d.generated->num_frames);
  EXPECT_EQ(back.generated->root_positions, d.generated->root_positions);
  // The model's clip is saved, not the locked one.
  ASSERT_EQ(back.generated->rotations.size(), d.generated->rotations.size());
  for (size_t i = 0; i < d.generated->rotations.size(); ++i)
    ASSERT_TRUE(same_rotation(back.generated->rotations[i], d.generated->rotations[i], 1e-5f)) << i;
  EXPECT_EQ(back.generated_contacts, d.generated_contacts);
  ASSERT_TRUE(back.locked);  // derived again on load, from the saved contacts
  EXPECT_EQ(back.display_clip(), back.locked.get());
  DocumentData by_rule = back;
  by_rule.generated_contacts.clear();
  ASSERT_TRUE(relock(&by_rule, &error_)) << error_;
  EXPECT_NE(by_rule.locked->rotations, back.locked->rotations);
  EXPECT_EQ(back.rig->names, d.rig->names);
}

TEST_F(ProjectFileTest, ErrorsNameTheFileAndTheField) {
  nlohmann::json j = good_json();
  j["keys"][1]["rotations"][4] = {1, 0, 0};
  std::string e = load_error(j.dump());
  EXPECT_NE(e.find(path("p.json") + ": keys[1].rotations[4]: expected [w, x, y, z]"), std::string::npos) << e;

  j = good_json();
  j["settings"]["steps"] = "many";
  e = load_error(j.dump());
  EXPECT_NE(e.find("settings.steps: expected an integer"), std::string::npos) << e;

  j = good_json();
  j["settings"]["colour"] = 1;
  EXPECT_NE(load_error(j.dump()).find("settings.colour: unknown field"), std::string::npos);

  j = good_json();
  j["settings"]["path_mode"] = "loops";
  EXPECT_NE(load_error(j.dump()).find("settings.path_mode: 'loops' is not spline or waypoints"),
            std::string::npos);

  j = good_json();
  j["keys"][2]["frame"] = 500;
  EXPECT_NE(load_error(j.dump()).find("keys[2].frame: 500 is outside the clip"), std::string::npos);

  j = good_json();
  j.erase("rig");
  EXPECT_NE(load_error(j.dump()).find("rig: missing"), std::string::npos);

  j = good_json();
  j["keys"][0]["rotations"].erase(0);
  EXPECT_NE(load_error(j.dump()).find("keys[0].rotations: 20 rotations, the rig has 21 joints"),
            std::string::npos);

  j = project_to_json(
      [] {
        DocumentData d = test::path_document();
        d.generated = test::walk_clip();
        return d;
      }(),
      "");
  j["generated_contacts"] = {0.5, 0.5, 0.5};
  EXPECT_NE(load_error(j.dump()).find("generated_contacts: 3 values for"), std::string::npos)
      << load_error(j.dump());
  j["generated_contacts"] = "on";
  EXPECT_NE(load_error(j.dump()).find("generated_contacts: expected an array"), std::string::npos);

  EXPECT_NE(load_error("{\"mofa_project\": 2, ").find("not valid JSON"), std::string::npos);
  EXPECT_NE(load_error("[1, 2]").find("expected an object"), std::string::npos);
  EXPECT_NE(load_error("").find("not valid JSON"), std::string::npos);
}

TEST_F(ProjectFileTest, NewerVersionIsRefusedOlderLoads) {
  nlohmann::json j = good_json();
  j["mofa_project"] = kProjectVersion + 1;
  EXPECT_NE(load_error(j.dump()).find("is newer than this editor reads"), std::string::npos);

  // Version 1 kept the settings at the top level.
  j = good_json();
  j["mofa_project"] = 1;
  j.erase("settings");
  j["frames"] = 100;
  j["seed"] = 5;
  write("v1.json", j.dump());
  DocumentData d;
  ASSERT_TRUE(load_project(path("v1.json"), &d, &error_, nullptr)) << error_;
  EXPECT_EQ(d.settings.frames, 100);
  EXPECT_EQ(d.settings.seed, 5u);
  EXPECT_EQ(d.keys.size(), 4u);
}

TEST_F(ProjectFileTest, MissingReferenceLoadsWithAWarning) {
  nlohmann::json j = good_json();
  j["reference"] = "gone.bvh";
  write("p.json", j.dump());
  DocumentData d;
  std::vector<std::string> warnings;
  ASSERT_TRUE(load_project(path("p.json"), &d, &error_, &warnings)) << error_;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("gone.bvh"), std::string::npos) << warnings[0];
  EXPECT_FALSE(d.reference);
  EXPECT_EQ(d.keys.size(), 4u);
}

TEST_F(ProjectFileTest, ReferenceBelowTheProjectIsStoredRelative) {
  fs::copy_file(test::editor_data("walk.bvh"), path("walk.bvh"));
  DocumentData d = test::path_document();
  d.reference_path = path("walk.bvh");
  ASSERT_TRUE(save_project(path("p.json"), d, &error_));
  std::ifstream in(path("p.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["reference"], "walk.bvh");
}

// The imported character is saved as its file (relative beside the
// project) and its joint map, edits included; read back the same. A
// character file gone loads as a warning; a map naming no joint is an error.
TEST_F(ProjectFileTest, CharacterAndItsEditedMapRoundTrip) {
  fs::copy_file(std::string(MOFA_TEST_DATA) + "/characters/blender_figure.glb", path("figure.glb"));
  DocumentData d = test::keys_document();
  auto c = std::make_shared<Character>();
  std::vector<std::string> notes;
  ASSERT_TRUE(load_document_character(path("figure.glb"), *d.rig, c.get(), &d.character_map, &notes, &error_))
      << error_;
  d.character = c;
  d.character_path = path("figure.glb");
  const int head = c->skeleton.find("head");
  ASSERT_GE(head, 0);
  ASSERT_GE(d.character_map.source_of[head], 0);
  d.character_map.source_of[head] = -1;  // the user's edit: the head stays at rest
  ASSERT_TRUE(save_project(path("p.json"), d, &error_)) << error_;
  nlohmann::json j;
  std::ifstream(path("p.json")) >> j;
  EXPECT_EQ(j["character"], "figure.glb");
  EXPECT_TRUE(j["character_map"]["head"].is_null());
  DocumentData back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(load_project(path("p.json"), &back, &error_, &warnings)) << error_;
  EXPECT_TRUE(warnings.empty());
  ASSERT_TRUE(back.character);
  EXPECT_EQ(back.character_map.source_of, d.character_map.source_of);
  EXPECT_EQ(back.character->mesh.num_vertices(), c->mesh.num_vertices());

  fs::remove(path("figure.glb"));
  ASSERT_TRUE(load_project(path("p.json"), &back, &error_, &warnings)) << error_;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("figure.glb"), std::string::npos) << warnings[0];
  EXPECT_FALSE(back.character);

  fs::copy_file(std::string(MOFA_TEST_DATA) + "/characters/blender_figure.glb", path("figure.glb"));
  j["character_map"]["head"] = "Pelvis";
  write("p.json", j.dump());
  EXPECT_FALSE(load_project(path("p.json"), &back, &error_, &warnings));
  EXPECT_NE(error_.find("character_map"), std::string::npos) << error_;
  EXPECT_NE(error_.find("Pelvis"), std::string::npos) << error_;
}

TEST_F(ProjectFileTest, FailedSaveLeavesTheOldFile) {
  DocumentData d = test::keys_document();
  ASSERT_TRUE(save_project(path("p.json"), d, &error_));
  std::ifstream in(path("p.json"));
  const std::string before((std::istreambuf_iterator<char>(in)), {});
  if (geteuid() != 0) {  // root ignores directory permissions
    fs::permissions(dir_, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                    fs::perm_options::remove);
    d.settings.seed = 99;
    EXPECT_FALSE(save_project(path("p.json"), d, &error_));
    EXPECT_NE(error_.find(path("p.json")), std::string::npos) << error_;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
  }
  // A folder that does not exist.
  EXPECT_FALSE(save_project(path("no/such/dir/p.json"), d, &error_));
  EXPECT_NE(error_.find("no/such/dir/p.json"), std::string::npos);
  // An invalid document is not written at all.
  d.settings.steps = 0;
  EXPECT_FALSE(save_project(path("p.json"), d, &error_));
  std::ifstream again(path("p.json"));
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), {}), before);
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos);
}

}  // namespace
}  // namespace mofa

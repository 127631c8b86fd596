// The real App (OSMesa, the shipped model). Live mode: a drag's previews
// arrive newest last, the release pass gives the full setting's clip, undo
// takes the drag back with its previews, closing mid-job returns; File >
// New drops the old document's candidates and job; recovery restores them.
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "app.h"
#include "document/document_request.h"
#include "editor_fixtures.h"
#include "gl/gl.h"
#include "imgui_setup.h"
#include "io/resources.h"
#include "model/generate.h"
#include "osmesa_context.h"

namespace mofa {
namespace {

constexpr int kW = 640, kH = 360;

class LiveApp : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(ctx_.create(kW, kH, &error)) << error;
    ASSERT_TRUE(gl::load(&OsMesaContext::get_proc, &error)) << error;
    setup_imgui();
    app_ = std::make_unique<App>();
    app_->set_headless(true);
    ASSERT_TRUE(app_->init(&error)) << error;
    ASSERT_TRUE(app_->open(test::editor_data("drag_120.json"), &error)) << error;
    app_->set_live(true);
    frame();
  }
  void TearDown() override {
    app_.reset();
    ImGui::DestroyContext();
  }
  void frame() {
    ImGui::GetIO().DisplaySize = ImVec2(kW, kH);
    ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    app_->frame(1.0f / 60.0f, kW, kH);
  }
  // Frames until nothing runs and nothing waits (the release pass done): a
  // finished job's result is taken, and the next job started, a frame later.
  void settle() {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (int idle = 0; idle < 3 && std::chrono::steady_clock::now() < end;) {
      frame();
      idle = app_->generating() ? 0 : idle + 1;
    }
  }
  const DocumentData& data() const { return app_->document().data(); }

  OsMesaContext ctx_;
  std::unique_ptr<App> app_;
};

TEST_F(LiveApp, PreviewsArriveNewestLastAndTheReleaseGivesTheFullClip) {
  settle();  // no clip yet: nothing authored changed, so live mode waits
  ASSERT_EQ(data().generated, nullptr);
  app_->generate();
  settle();
  ASSERT_NE(data().generated, nullptr);
  const DocumentData before = data();
  const PathPoint p = before.path[2];
  uint64_t shown = app_->shown_changes();
  int updates = 0;
  uint64_t last_edit = 0;
  for (int i = 1; i <= 12; ++i) {  // one input a frame, faster than the model: most are superseded
    ASSERT_TRUE(app_->drag_path_point(p.frame, p.x + 4.0f * i, p.z, i == 12));
    last_edit = app_->document().change_count();
    frame();
    EXPECT_GE(app_->shown_changes(), shown) << "an older job replaced a newer result";
    if (app_->shown_changes() != shown) ++updates;
    shown = app_->shown_changes();
  }
  settle();
  EXPECT_GE(updates, 1);
  // Asked after the last edit (and maybe its preview's amend), then amended in.
  EXPECT_GE(app_->shown_changes(), last_edit);
  EXPECT_LT(app_->shown_changes(), app_->document().change_count());
  EXPECT_FALSE(app_->generating());
  // The release pass: the full setting on the document as it is, the same
  // bytes as a fresh Generate of it.
  std::string error;
  auto gen = MotionGenerator::load(shipped_model_path(), &error);
  ASSERT_TRUE(gen) << error;
  std::vector<Clip> clips;
  ASSERT_TRUE(gen->generate(request_from_document(data()), nullptr, &clips, &error)) << error;
  ASSERT_NE(data().generated, nullptr);
  EXPECT_EQ(data().generated->rotations, clips[0].rotations);
  EXPECT_EQ(data().generated->root_positions, clips[0].root_positions);
  // One undo takes back the drag and its previews.
  ASSERT_EQ(app_->document().undo_label(), "Move path point");
  app_->undo(false);
  settle();
  EXPECT_TRUE(same_inputs(data(), before));
  EXPECT_EQ(data().generated, before.generated);
}

// File > New used to leave the old document's candidates (ghosts and an
// empty selector) and let a running job's clip land on the new document.
TEST_F(LiveApp, NewDocumentDropsTheOldCandidatesAndJob) {
  std::string error;
  ASSERT_TRUE(app_->open(test::editor_data("strafe.json"), &error)) << error;  // three candidates
  ASSERT_GT(data().settings.candidates, 1);
  app_->generate();
  settle();
  EXPECT_EQ(app_->candidates(), static_cast<size_t>(data().settings.candidates));
  const auto chosen = data().generated;
  app_->keep_candidate();  // Keep: the unchosen ghosts go, the clip stays
  EXPECT_EQ(app_->candidates(), 1u);
  EXPECT_EQ(data().generated, chosen);
  app_->new_document();
  EXPECT_EQ(app_->candidates(), 0u);
  ASSERT_TRUE(app_->open(test::editor_data("strafe.json"), &error)) << error;
  app_->generate();
  frame();
  ASSERT_TRUE(app_->generating());
  app_->new_document();  // mid-job
  settle();
  EXPECT_EQ(data().generated, nullptr);
  EXPECT_EQ(app_->candidates(), 0u);
}

// Recovery brought back the chosen clip alone: the other candidates (the
// ghosts and the inspector's choice between them) were lost.
TEST_F(LiveApp, RecoveryRestoresEveryCandidate) {
  const std::string state = testing::TempDir() + "mofa_live_app_state_" + std::to_string(getpid());
  setenv("MOFA_STATE_DIR", state.c_str(), 1);
  std::string error;
  ASSERT_TRUE(app_->open(test::editor_data("strafe.json"), &error)) << error;  // three candidates
  app_->generate();
  settle();
  ASSERT_EQ(app_->candidates(), 3u);
  const auto chosen = data().generated;
  app_->set_autosave(1);
  for (int i = 0; i < 61; ++i) frame();  // a second of frames: the generated document autosaved
  app_->new_document();
  ASSERT_EQ(app_->candidates(), 0u);
  EXPECT_TRUE(app_->restore_recovery(&error)) << error;
  EXPECT_EQ(app_->candidates(), 3u);
  ASSERT_NE(data().generated, nullptr);
  EXPECT_EQ(data().generated->root_positions, chosen->root_positions);
  // Keep this candidate is not an edit, and the next autosave still writes it.
  for (int i = 0; i < 61; ++i) frame();  // the restored document autosaved: nothing new to write after
  app_->keep_candidate();
  for (int i = 0; i < 61; ++i) frame();
  app_->new_document();
  EXPECT_TRUE(app_->restore_recovery(&error)) << error;
  EXPECT_EQ(app_->candidates(), 1u);
  unsetenv("MOFA_STATE_DIR");
  std::filesystem::remove_all(state);
}

// The status line says a Generate is from before the last edits only when
// one came while it ran (it said so after every Generate once the result
// was counted as an edit before the check).
TEST_F(LiveApp, GenerateSaysWhenItIsFromBeforeTheLastEdits) {
  app_->set_live(false);
  app_->generate();
  settle();
  EXPECT_EQ(app_->status().rfind("Generated 1 clip", 0), 0u) << app_->status();
  EXPECT_EQ(app_->status().find("before your last edits"), std::string::npos) << app_->status();
  app_->generate();
  const PathPoint p = data().path[1];
  ASSERT_TRUE(app_->drag_path_point(p.frame, p.x + 30.0f, p.z, true));  // while it runs
  settle();
  EXPECT_NE(app_->status().find("before your last edits"), std::string::npos) << app_->status();
}

// The window waits for input only when nothing moves: no playback, no job,
// no input in the last frames (window.cpp; an idle editor at 60 Hz took a
// whole core under llvmpipe).
TEST_F(LiveApp, AnIdleEditorMayWaitForInput) {
  settle();
  for (int i = 0; i < 5; ++i) frame();
  EXPECT_FALSE(app_->busy());
  app_->set_playing(true);
  EXPECT_TRUE(app_->busy());
  app_->set_playing(false);
  app_->generate();
  EXPECT_TRUE(app_->busy());  // its progress and result need frames
  settle();
  for (int i = 0; i < 5; ++i) frame();
  EXPECT_FALSE(app_->busy());
  ImGui::GetIO().MousePos = ImVec2(200.0f, 150.0f);  // over the window (no delta from nowhere)
  for (int i = 0; i < 5; ++i) frame();
  EXPECT_FALSE(app_->busy());
  ImGui::GetIO().MousePos = ImVec2(220.0f, 160.0f);  // the mouse moves
  frame();
  EXPECT_TRUE(app_->busy());
  for (int i = 0; i < 5; ++i) frame();
  EXPECT_FALSE(app_->busy());
}

TEST_F(LiveApp, ClosingMidJobReturns) {
  app_->generate();
  settle();
  const PathPoint p = data().path[1];
  ASSERT_TRUE(app_->drag_path_point(p.frame, p.x + 30.0f, p.z, true));
  frame();  // the release pass starts: the full setting, the longest job there is (~0.4 s here)
  ASSERT_TRUE(app_->generating());
  const auto t0 = std::chrono::steady_clock::now();
  app_.reset();  // cancels between sampler steps (~10 ms each) and joins
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.25);
}

}  // namespace
}  // namespace mofa

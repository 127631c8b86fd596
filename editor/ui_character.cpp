// The user's character: File > Import Character, the inspector's Character
// section (what drives each of its joints, editable), and its pose for the
// viewport: the shown pose carried onto it through the document's map.
#include <imgui.h>

#include <filesystem>

#include "app.h"
#include "character/import_character.h"
#include "document/document_data.h"
#include "retarget/retarget.h"

namespace mofa {

void App::import_character(const std::string& path) {
  DocumentData d = doc_.data();
  auto c = std::make_shared<Character>();
  std::vector<std::string> notes;
  std::string error;
  if (!load_document_character(path, *d.rig, c.get(), &d.character_map, &notes, &error))
    return set_status(error, true);
  std::error_code ec;
  d.character_path = std::filesystem::absolute(path, ec).lexically_normal().string();
  d.character = c;
  if (!doc_.apply("Import Character", std::move(d), 0, &error)) return set_status(error, true);
  std::string said;
  for (const std::string& n : notes) said += "; " + n;
  set_status("Character " + c->name + ": " + std::to_string(c->skeleton.num_joints()) + " joints, " +
             std::to_string(driven_joints(doc_.data().character_map)) + " driven by the rig, " +
             std::to_string(c->mesh.num_vertices()) + " vertices" + said);
}

void App::remove_character() {
  DocumentData d = doc_.data();
  d.character.reset();
  d.character_path.clear();
  d.character_map = JointMap{};
  std::string error;
  if (!doc_.apply("Remove Character", std::move(d), 0, &error)) return set_status(error, true);
  set_status("Character removed: the mannequin plays the clip");
}

bool App::character_pose(const Skeleton& shown, const ShownPose& pose, std::vector<Vec3>* positions,
                         std::vector<Quat>* rotations) const {
  const DocumentData& d = doc_.data();
  Clip one, on_character;
  one.skeleton = shown;
  one.fps = d.settings.fps;
  one.num_frames = 1;
  one.rotations = pose.local;
  one.root_positions = {pose.root};
  std::string error;
  if (!clip_on_character(d, one, *rest_, &on_character, &error)) return false;
  const Skeleton& sk = d.character->skeleton;
  positions->resize(sk.num_joints());
  rotations->resize(sk.num_joints());
  forward_kinematics(sk, on_character.frame_rotations(0), on_character.root_positions[0], positions->data(),
                     rotations->data());
  return true;
}

void App::draw_character_inspector() {
  // Copies: an edit below replaces the document's data mid-loop.
  const std::shared_ptr<const Character> own = doc_.data().character;
  const std::shared_ptr<const Skeleton> rig = doc_.data().rig;
  if (!own) {
    ImGui::TextDisabled("The mannequin. File > Import Character brings your own (FBX, glTF, BVH).");
    return;
  }
  const JointMap map = doc_.data().character_map;
  ImGui::Text("%s", own->name.c_str());
  ImGui::TextWrapped("%d joints (%d driven), %zu vertices", own->skeleton.num_joints(), driven_joints(map),
                     own->mesh.num_vertices());
  if (ImGui::Button("Remove")) return remove_character();
  // The map: each of the character's joints and the rig joint driving it.
  if (!ImGui::TreeNode("Joint map")) return;
  for (int t = 0; t < own->skeleton.num_joints(); ++t) {
    const int s = map.source_of[t];
    ImGui::PushID(t);
    if (ImGui::BeginCombo(own->skeleton.names[t].c_str(), s >= 0 ? rig->names[s].c_str() : "(rest)")) {
      for (int k = -1; k < rig->num_joints(); ++k) {
        if (!ImGui::Selectable(k >= 0 ? rig->names[k].c_str() : "(rest)", k == s) || k == s) continue;
        DocumentData e = doc_.data();
        e.character_map.source_of[t] = k;
        std::string error;
        if (!doc_.apply("Map " + own->skeleton.names[t], std::move(e), 0, &error)) set_status(error, true);
      }
      ImGui::EndCombo();
    }
    ImGui::PopID();
  }
  ImGui::TreePop();
}

}  // namespace mofa

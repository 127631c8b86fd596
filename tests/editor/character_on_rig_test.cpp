// A character plays the rig's clip (clip_on_character): Khronos'
// RiggedFigure, whose joint names follow no scheme and whose legs and feet
// are boxes, so a twist shows. Laid against the rig's rest pose (every limb
// along the spine) its right leg and both feet came out turned back to
// front and its soles 20 cm under the floor; against the rig standing they
// face the way it walks, on the ground.
#include <gtest/gtest.h>

#include <algorithm>

#include "bvh/bvh.h"
#include "character/character.h"
#include "editor_fixtures.h"
#include "io/resources.h"
#include "retarget/joint_map.h"

namespace mofa {
namespace {

TEST(CharacterOnRig, RiggedFigureFacesTheWayTheRigWalksOnTheGround) {
  DocumentData d = test::keys_document();  // walk.bvh's rig
  auto figure = std::make_shared<Character>();
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(load_document_character(std::string(MOFA_TEST_DATA) + "/characters/RiggedFigure.glb", *d.rig,
                                      figure.get(), &d.character_map, &warnings, &error))
      << error;
  d.character = figure;
  Clip standing;
  ASSERT_TRUE(load_bvh_clip(resource_path("assets/rigs/default.bvh"), &standing, &error)) << error;
  const auto walk = test::walk_clip();  // along +Z, as the figure faces in its bind pose
  Clip on_figure;
  ASSERT_TRUE(clip_on_character(d, *walk, standing, &on_figure, &error)) << error;

  const Skeleton& sk = figure->skeleton;
  const std::vector<BodyPart> parts = body_parts(sk, nullptr);
  const int J = sk.num_joints();
  std::vector<Vec3> p(J);
  std::vector<Quat> r(J);
  std::vector<glm::mat4> m;
  for (int f = 0; f < on_figure.num_frames; f += 5) {
    forward_kinematics(sk, on_figure.frame_rotations(f), on_figure.root_positions[f], p.data(), r.data());
    for (BodyPart b : {BodyPart::kUpperLegL, BodyPart::kUpperLegR, BodyPart::kLowerLegL, BodyPart::kLowerLegR,
                       BodyPart::kFootL, BodyPart::kFootR, BodyPart::kUpperArmL, BodyPart::kUpperArmR}) {
      const int j = static_cast<int>(std::find(parts.begin(), parts.end(), b) - parts.begin());
      ASSERT_LT(j, J) << body_part_name(b);
      const Vec3 front = r[j] * glm::inverse(figure->bind_rotations[j]) * Vec3(0, 0, 1);
      EXPECT_GT(front.z, 0.5f) << body_part_name(b) << " at frame " << f;
    }
    skinning_matrices(*figure, p.data(), r.data(), &m);
    const std::vector<Vec3> v = skin_positions(*figure, m);
    float lowest = v[0].y;
    for (const Vec3& q : v) lowest = std::min(lowest, q.y);
    EXPECT_NEAR(lowest, 0.0f, 6.0f) << "frame " << f;  // a walk has a foot down on every frame
  }
}

}  // namespace
}  // namespace mofa

// Objects whose mesh frame F is off the centre of mass or not principal: tag layouts (given in
// F) meet the body frame O, and the shipped cylinder and L-bracket run in an episode.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cosim/episode.h"
#include "cosim/object_tags.h"
#include "support/episode_fixture.h"
#include "support/moved_object.h"

namespace vfg::cosim {
namespace {

// One tag on the box's +x face, in the box's own frame B.
cam::TagLayout BoxTagOnPlusX() {
  cam::TagLayout layout;
  cam::ObjectFace face;
  face.name = "px";
  face.origin = Eigen::Vector3d(0.03, 0, 0);
  face.normal = Eigen::Vector3d::UnitX();
  face.u_axis = Eigen::Vector3d::UnitY();
  face.u_range = Eigen::Vector2d(-0.02, 0.02);
  face.v_range = Eigen::Vector2d(-0.015, 0.015);
  layout.faces.push_back(face);
  cam::TagPlacement tag;
  tag.face = "px";
  tag.size_m = 0.02;
  tag.position = Eigen::Vector2d(0.004, -0.002);
  tag.rotation_deg = 30.0;
  layout.tags.push_back(tag);
  layout.Derive();
  return layout;
}

// The same tag written in the off-centre copy's mesh frame F puts its corners where the box's
// are: the copy's body pose times its tag poses (TagsInBodyFrame) equals the box's.
TEST(ObjectFrames, ATagLayoutInTheMeshFrameSitsWhereTheBoxsTagSits) {
  const auto dir = testing::FreshDir("object_frames_tags");
  const Eigen::Isometry3d X_FB = testing::OffCentrePose();
  const model::RigidObjectModel copy =
      model::LoadObjectUrdf(testing::WriteMovedBox(dir, X_FB, testing::CopyInertial::kNone));
  const cam::TagLayout in_B = BoxTagOnPlusX();
  cam::TagLayout in_F = in_B;  // the face as the copy's author would write it, in F
  in_F.faces[0].origin = X_FB * in_B.faces[0].origin;
  in_F.faces[0].normal = X_FB.linear() * in_B.faces[0].normal;
  in_F.faces[0].u_axis = X_FB.linear() * in_B.faces[0].u_axis;
  in_F.Derive();
  const cam::TagLayout in_O = TagsInBodyFrame(copy, in_F);
  // World: the box's body at X_WB, so the copy's file frame at X_WB X_FB^-1, its body there.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.2, 0.5, 0.7);
  const Eigen::Isometry3d X_WO = X_WB * X_FB.inverse() * copy.X_OF.inverse();
  const Eigen::Isometry3d box_W = X_WB * in_B.tags[0].X_OT, copy_W = X_WO * in_O.tags[0].X_OT;
  EXPECT_LT((box_W.matrix() - copy_W.matrix()).norm(), 1e-12);
  // The shipped prism's layout is untouched (F = O).
  const model::RigidObjectModel prism = testing::PaperPrism();
  const cam::TagLayout prism_tags = cam::LoadTagLayout(testing::Asset("prism_tags.yaml"));
  const cam::TagLayout same = TagsInBodyFrame(prism, prism_tags);
  for (std::size_t i = 0; i < prism_tags.tags.size(); ++i)
    EXPECT_EQ(same.tags[i].X_OT.matrix(), prism_tags.tags[i].X_OT.matrix());
}

// The shipped cylinder and L-bracket (mesh frames at the bottom lid and the outer corner; the
// bracket collides as its convex hull until convex decomposition lands) run with the oracle: the
// trace's x is the centre of mass, which starts at initial_state's object_position (the body frame
// O's origin), and stays finite.
TEST(ObjectFrames, TheCylinderAndTheLBracketRunWithTheOracle) {
  for (const std::string object : {"cylinder/cylinder.urdf", "l_bracket/l_bracket.urdf"}) {
    Scenario s = LoadScenario(
        testing::SourceRoot() / "experiments" / "paper_ground_truth.yaml",
        std::vector<std::string>{"model.object=../assets/objects/" + object, "duration_s=0.05",
                                 "camera.tags=auto"});  // the prism's layout is off these meshes
    Episode episode(s);
    Trace trace(Episode::TraceColumns(s));
    const EpisodeSummary summary = episode.Run(testing::TraceTo(&trace));
    // The prism's posture does not grasp them (grasp synthesis is issue 27's): ok or dropped, but
    // neither diverged nor an error.
    EXPECT_TRUE(summary.status == RunStatus::kOk || summary.status == RunStatus::kDropped)
        << object << ": " << summary.status_detail;
    ASSERT_GE(trace.rows(), 5u);  // every 10 ms
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(trace.at(0, trace.Column(std::string(1, "xyz"[i]))), s.initial.object_position[i],
                  1e-6)
          << object;
    for (std::size_t r = 0; r < trace.rows(); ++r)
      EXPECT_TRUE(std::isfinite(trace.at(r, trace.Column("z")))) << object;
  }
}

}  // namespace
}  // namespace vfg::cosim

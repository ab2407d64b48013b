// The controller registry: built-ins by name, a test's own controller, clear errors.

#include "control/controller_registry.h"

#include <gtest/gtest.h>

#include "control/controller_config.h"
#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::control {
namespace {

// Applies u = -C qd only (no grasp at all), counting its updates in the state's memory.
class DampingOnly final : public Controller {
 public:
  explicit DampingOnly(const ControllerContext& c) : damping_(c.gains.damping) {}
  ControlOutput Compute(const ControlInput& in, ControllerState* state) const override {
    if (state->memory.size() == 0) state->memory = Eigen::VectorXd::Zero(1);
    state->memory[0] += 1;
    ControlOutput out;
    out.torques.u = -damping_.cwiseProduct(in.qd);
    return out;
  }

 private:
  Eigen::VectorXd damping_;
};

TEST(ControllerRegistry, ListsTheBuiltIns) {
  const std::vector<std::string> names = ControllerNames();
  for (const char* name : {"paper", "hold_last", "grasp_only", "oracle"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  EXPECT_EQ(FindController("oracle")->pose_source, PoseSource::kTruth);
  EXPECT_EQ(FindController("paper")->pose_source, PoseSource::kEstimator);
  EXPECT_EQ(FindController("no_such"), nullptr);
}

TEST(ControllerRegistry, BuildsARegisteredControllerOfOurOwn) {
  RegisterController({"damping_only_unit", "test", PoseSource::kEstimator,
                      [](const ControllerContext& c) { return std::make_unique<DampingOnly>(c); }});
  const model::HandArmModel hand = testing::PaperHand();
  model::KinematicsData kin(hand);
  const Eigen::VectorXd q = testing::Table3Q();
  model::ComputeKinematics(hand, q, &kin);
  const ControllerConfig config = PaperTable2();
  const std::unique_ptr<Controller> c = MakeController("damping_only_unit", config.Context(hand));
  const Eigen::VectorXd qd = Eigen::VectorXd::Constant(18, 0.5);
  ControllerState state;
  const ControlOutput out = c->Compute({0.0, q, kin, qd, std::nullopt}, &state);
  EXPECT_LT((out.torques.u + 0.5 * config.damping).norm(), 1e-15);
  c->Compute({0.0, q, kin, qd, std::nullopt}, &state);
  EXPECT_EQ(state.memory[0], 2.0);
}

TEST(ControllerRegistry, UnknownNamesAndEmptyEntriesAreErrors) {
  try {
    MakeController("no_such", {});
    FAIL() << "no error";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no controller named 'no_such' (registered: "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("paper"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RegisterController({"", "", PoseSource::kEstimator, nullptr}), vfg::Error);
}

}  // namespace
}  // namespace vfg::control

#include "camera/vision/pose_estimator_config.h"

namespace vfg::cam {

void PoseEstimatorConfig::Validate() const { ValidateFields(*this, "pose"); }

PoseEstimatorConfig ParsePoseEstimatorConfig(const vfg::ConfigNode& node) {
  PoseEstimatorConfig c;
  ReadFields(node, c);
  return c;
}

}  // namespace vfg::cam

#include "camera/vision/pose_estimator_config.h"

namespace vfg::cam {

void PoseEstimatorConfig::Validate() const { ValidateFields(*this, "pose"); }

}  // namespace vfg::cam

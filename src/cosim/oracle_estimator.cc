// The oracle estimator: the true object pose at mid-exposure, on the camera's frame times (so
// latency and the availability rules still apply, but no vision error or occlusion does).

#include "cosim/estimator.h"

namespace vfg::cosim {
namespace {

class OracleEstimator final : public Estimator {
 public:
  Estimate Process(const CapturedFrame& frame) override {
    cam::ObjectPoseMeasurement m;
    m.t_capture_us = frame.t_capture_us;
    m.X_WO = frame.X_WO_true;
    m.X_CO = frame.X_WC.inverse() * frame.X_WO_true;
    return {m, {}, 0.0, 0.0};
  }
};

}  // namespace

EstimatorEntry OracleEstimatorEntry() {
  return {"oracle", "the true object pose at mid-exposure (camera timing, no vision errors)",
          [](const EstimatorContext&) { return std::make_unique<OracleEstimator>(); }, true};
}

}  // namespace vfg::cosim

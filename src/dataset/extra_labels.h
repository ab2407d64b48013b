#pragma once
// vfgrasp's own labels, beside BOP's, as one JSON value per image (README.md in this folder):
//   scene_tags.json   each tag's ground truth and the detector's outcome, every detection
//   scene_pose.json   the pose estimator's result and its outcome
//   scene_robot.json  which camera (its name in the rig), capture time, controller mode,
//                     fingertip contacts
// Units are in the key names (_px, _mm, _deg, _m, _N, _s); NaN is written as null.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/frame_labeler.h"

namespace vfg::dataset {

/// scene_tags.json's entry: {"tags": [...], "detections": [...]}.
nlohmann::json TagsJson(const FrameLabels& labels);

/// scene_pose.json's entry.
nlohmann::json PoseJson(const FrameLabels& labels);

/// scene_robot.json's entry; `fingertip_names` name the contacts in order.
nlohmann::json RobotJson(const FrameLabels& labels,
                         const std::vector<std::string>& fingertip_names);

}  // namespace vfg::dataset

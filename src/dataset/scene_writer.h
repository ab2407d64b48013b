#pragma once
// One BOP scene folder (<split>/<scene_id:06d>/): each frame's PNGs as it comes, the JSON files
// when the scene ends. Everything in it is a function of that scene's frames only, written with
// fixed PNG settings and fixed JSON formatting, so a scene's bytes do not depend on what else
// runs.
//
//   rgb/IMID.png, depth/IMID.png, mask/IMID_000000.png, mask_visib/IMID_000000.png
//   scene_camera.json, scene_gt.json, scene_gt_info.json          (BOP)
//   scene_tags.json, scene_pose.json, scene_robot.json, scene_episode.json   (vfgrasp)
// IMID is the image id: 0, 1, 2, ... over the frames written (six digits).

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/frame_labeler.h"
#include "dataset/image_writer.h"

namespace vfg::dataset {

/// The scene's JSON files that map each image id ("0", "1", ...) to its labels, as Finish writes
/// them, and the one with the episode's result.
inline constexpr const char* kSceneImageMaps[] = {"scene_camera.json",  "scene_gt.json",
                                                  "scene_gt_info.json", "scene_tags.json",
                                                  "scene_pose.json",    "scene_robot.json"};
inline constexpr const char* kSceneEpisodeFile = "scene_episode.json";

class SceneWriter {
 public:
  /// Creates the scene's folders (throws vfg::Error if it cannot). PNGs go through `images`.
  SceneWriter(const std::filesystem::path& scene_dir, double depth_scale, ImageWriter* images,
              std::vector<std::string> fingertip_names);

  /// Queues one frame's images and keeps its labels.
  void Add(const FrameLabels& labels);
  /// Waits for the images, then writes the JSON files; `episode` goes to scene_episode.json.
  void Finish(const nlohmann::json& episode);

  int frames() const { return next_id_; }

 private:
  std::filesystem::path dir_;
  double depth_scale_;
  ImageWriter* images_;
  std::vector<std::string> fingertip_names_;
  int next_id_ = 0;
  std::map<int, nlohmann::json> camera_, gt_, gt_info_, tags_, pose_, robot_;
};

}  // namespace vfg::dataset

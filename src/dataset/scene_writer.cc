#include "dataset/scene_writer.h"

#include <fmt/format.h>

#include <iterator>
#include <type_traits>

#include "core/error.h"
#include "dataset/bop_format.h"
#include "dataset/extra_labels.h"

namespace vfg::dataset {

namespace fs = std::filesystem;

SceneWriter::SceneWriter(const fs::path& scene_dir, double depth_scale, ImageWriter* images,
                         std::vector<std::string> fingertip_names)
    : dir_(scene_dir),
      depth_scale_(depth_scale),
      images_(images),
      fingertip_names_(std::move(fingertip_names)) {
  for (const char* sub : {"rgb", "depth", "mask", "mask_visib"}) {
    std::error_code ec;
    fs::create_directories(dir_ / sub, ec);
    if (ec)
      throw vfg::Error(fmt::format("cannot create '{}': {}", (dir_ / sub).string(), ec.message()));
  }
}

void SceneWriter::Add(const FrameLabels& l) {
  const int id = next_id_++;
  const std::string image = fmt::format("{:06d}.png", id);
  const std::string mask = fmt::format("{:06d}_{:06d}.png", id, 0);
  images_->Submit({{dir_ / "rgb" / image, l.rgb},
                   {dir_ / "depth" / image, &l.depth},
                   {dir_ / "mask" / mask, &l.mask},
                   {dir_ / "mask_visib" / mask, &l.mask_visib}});

  camera_[id] = {{"cam_K", RowMajor(l.K)},
                 {"cam_R_w2c", RowMajor(l.X_CW.linear())},
                 {"cam_t_w2c", Vector(1e3 * l.X_CW.translation())},
                 {"depth_scale", depth_scale_}};
  gt_[id] = nlohmann::json::array({{{"cam_R_m2c", RowMajor(l.X_CM.linear())},
                                    {"cam_t_m2c", Vector(1e3 * l.X_CM.translation())},
                                    {"obj_id", kPrismObjectId}}});
  const GtInfo& g = l.info;
  gt_info_[id] = nlohmann::json::array({{{"bbox_obj", g.bbox_obj},
                                         {"bbox_visib", g.bbox_visib},
                                         {"px_count_all", g.px_count_all},
                                         {"px_count_valid", g.px_count_valid},
                                         {"px_count_visib", g.px_count_visib},
                                         {"visib_fract", g.visib_fract}}});
  tags_[id] = TagsJson(l);
  pose_[id] = PoseJson(l);
  robot_[id] = RobotJson(l, fingertip_names_);
}

void SceneWriter::Finish(const nlohmann::json& episode) {
  images_->Flush();
  const std::map<int, nlohmann::json>* maps[] = {&camera_, &gt_,   &gt_info_,
                                                 &tags_,   &pose_, &robot_};
  static_assert(std::extent_v<decltype(maps)> == std::extent_v<decltype(kSceneImageMaps)>);
  for (std::size_t i = 0; i < std::size(maps); ++i)
    WriteImageMap(dir_ / kSceneImageMaps[i], *maps[i]);
  WriteTextFile(dir_ / kSceneEpisodeFile, episode.dump(2) + "\n");
}

}  // namespace vfg::dataset

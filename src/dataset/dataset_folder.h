#pragma once
// The on-disk state of a dataset folder, written by one process or by several shards at once
// (Slurm array tasks on a shared filesystem). Every scene is written aside and renamed into
// place when whole, so a killed writer leaves no half scene; the manifest appears only when
// every episode's scene is there, so an incomplete folder never looks like a dataset.
//
//   .vfgrasp-dataset-plan.json   while incomplete: episode count, split, first scene id and every
//                                manifest field that does not depend on the episodes
//   models/, camera.json, dataset.yaml   the files every scene shares (each shard checks them)
//   <split>/.<scene>.partial/    a scene being written
//   <split>/<scene>/             a committed scene; its scene_episode.json is the episode's result
//   vfgrasp_dataset.json         the manifest, written (and the plan removed) once all are in
//
// A finished folder holds the same bytes whether one process or N shards wrote it.

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/shard.h"

namespace vfg::dataset {

inline constexpr const char* kManifestFile = "vfgrasp_dataset.json";
inline constexpr const char* kPlanFile = ".vfgrasp-dataset-plan.json";

/// What a folder is to hold, fixed before any episode runs.
struct DatasetPlan {
  int episodes = 0;
  std::string split;
  int first_scene_id = 0;
  /// Every field of the manifest but `episodes`, `images` and `truncated_images`.
  nlohmann::json manifest_head = nlohmann::json::object();
};

/// Writes the shared files (`write_shared` writes them into the folder it is given) and the
/// plan into `dir`, or checks that the ones already there hold the same bytes. Throws vfg::Error
/// naming the first file that differs (another dataset file or vfgrasp version wrote `dir`).
void PrepareDatasetFolder(const std::filesystem::path& dir, const DatasetPlan& plan,
                          const std::function<void(const std::filesystem::path&)>& write_shared);

/// The plan of an incomplete folder, or the one the manifest of a complete folder implies.
/// Throws vfg::Error if `dir` holds neither.
DatasetPlan ReadDatasetPlan(const std::filesystem::path& dir);

std::filesystem::path SceneDir(const std::filesystem::path& dir, const DatasetPlan& plan,
                               int episode);
/// Where episode `episode`'s scene is written before CommitScene renames it into place.
std::filesystem::path SceneStagingDir(const std::filesystem::path& dir, const DatasetPlan& plan,
                                      int episode);
void CommitScene(const std::filesystem::path& dir, const DatasetPlan& plan, int episode);
/// True if the scene of `episode` is committed.
bool SceneCommitted(const std::filesystem::path& dir, const DatasetPlan& plan, int episode);
/// Removes the staging folders of `shard`'s episodes (left by a killed writer of that shard).
void RemoveSceneLeftovers(const std::filesystem::path& dir, const DatasetPlan& plan,
                          const Shard& shard);

/// Writes the manifest if every episode's scene is committed and removes the plan. Returns
/// whether the folder is complete (also when it already was).
bool FinalizeDataset(const std::filesystem::path& dir);

/// Which episodes a folder holds.
struct DatasetFolderState {
  DatasetPlan plan;
  std::vector<int> committed, missing;
  std::map<std::string, int> statuses;  ///< committed episodes by their run status
  bool complete = false;                ///< the manifest is written
};
DatasetFolderState ReadDatasetFolder(const std::filesystem::path& dir);

/// True if `dir` holds a dataset's plan or manifest.
bool IsDatasetFolder(const std::filesystem::path& dir);

/// Checks that every shard folder (and `out`, if it is a dataset folder) holds shards of the
/// same dataset (else names the first field that differs, with both values) and that each of
/// their committed scenes reads whole: every JSON file parses, scene_episode.json holds the
/// manifest's fields and each image map one entry per image. Throws vfg::Error naming the file.
void CheckDatasetShards(const std::vector<std::filesystem::path>& shards,
                        const std::filesystem::path& out);

/// Copies the committed scenes of each shard folder into `out` (which may be one of them) after
/// CheckDatasetShards, then finalizes `out` if it is complete. Returns its state.
/// `before_writing` runs after the checks, before anything is written.
DatasetFolderState MergeDatasetFolders(const std::vector<std::filesystem::path>& shards,
                                       const std::filesystem::path& out,
                                       const std::function<void()>& before_writing = {});

}  // namespace vfg::dataset

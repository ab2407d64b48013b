#include "dataset/dataset_folder.h"

#include <fmt/format.h>
#include <unistd.h>

#include "core/error.h"
#include "core/files.h"

namespace vfg::dataset {

namespace fs = std::filesystem;

namespace {

// The manifest fields that depend on the episodes (the rest is the plan's head).
const char* const kEpisodeFields[] = {"episodes", "images", "truncated_images"};
// What an episode's line in the manifest holds, from its scene_episode.json.
const char* const kManifestEpisodeKeys[] = {"episode", "scene_id",      "status",
                                            "images",  "camera_frames", "sim_time_s"};

nlohmann::json ReadJsonFile(const fs::path& file) {
  try {
    return nlohmann::json::parse(ReadFileBytes(file));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

nlohmann::json PlanJson(const DatasetPlan& p) {
  return {{"episodes", p.episodes},
          {"split", p.split},
          {"first_scene_id", p.first_scene_id},
          {"manifest_head", p.manifest_head}};
}

std::string PlanText(const DatasetPlan& p) { return PlanJson(p).dump(2) + "\n"; }

DatasetPlan PlanFromManifest(const nlohmann::json& m) {
  DatasetPlan p;
  p.episodes = static_cast<int>(m.at("episodes").size());
  p.split = m.at("split").get<std::string>();
  p.first_scene_id = m.at("first_scene_id").get<int>();
  p.manifest_head = m;
  for (const char* key : kEpisodeFields) p.manifest_head.erase(key);
  return p;
}

// Moves every file under `from` to the same place under `to`, or checks that the one there
// holds the same bytes.
void InstallOrCheck(const fs::path& from, const fs::path& to) {
  for (const auto& entry : fs::recursive_directory_iterator(from)) {
    if (!entry.is_regular_file()) continue;
    const fs::path target = to / fs::relative(entry.path(), from);
    if (fs::exists(target)) {
      if (ReadFileBytes(target) != ReadFileBytes(entry.path()))
        throw Error(fmt::format(
            "{} differs from what this dataset file writes there: {} holds (shards of) "
            "another dataset or was written by another vfgrasp version; use a new --out",
            target.string(), to.string()));
      continue;
    }
    fs::create_directories(target.parent_path());
    fs::rename(entry.path(), target);
  }
}

// The files a dataset folder shares between its scenes: top-level files (not hidden, not the
// manifest) and everything under models/.
void CopySharedFiles(const fs::path& from, const fs::path& to) {
  for (const auto& entry : fs::directory_iterator(from)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name[0] != '.' && name != kManifestFile)
      fs::copy_file(entry.path(), to / name);
  }
  if (fs::is_directory(from / "models"))
    fs::copy(from / "models", to / "models", fs::copy_options::recursive);
}

}  // namespace

bool IsDatasetFolder(const fs::path& dir) {
  return fs::is_regular_file(dir / kPlanFile) || fs::is_regular_file(dir / kManifestFile);
}

DatasetPlan ReadDatasetPlan(const fs::path& dir) {
  if (fs::is_regular_file(dir / kManifestFile))
    return PlanFromManifest(ReadJsonFile(dir / kManifestFile));
  if (!fs::is_regular_file(dir / kPlanFile))
    throw Error(fmt::format("{}: not a dataset folder (no {} or {})", dir.string(), kManifestFile,
                            kPlanFile));
  const nlohmann::json j = ReadJsonFile(dir / kPlanFile);
  DatasetPlan p;
  p.episodes = j.at("episodes").get<int>();
  p.split = j.at("split").get<std::string>();
  p.first_scene_id = j.at("first_scene_id").get<int>();
  p.manifest_head = j.at("manifest_head");
  return p;
}

void PrepareDatasetFolder(const fs::path& dir, const DatasetPlan& plan,
                          const std::function<void(const fs::path&)>& write_shared) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  const fs::path tmp = dir / fmt::format(".shared.tmp-{}", ::getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    write_shared(tmp);
    InstallOrCheck(tmp, dir);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(tmp);
  if (fs::is_regular_file(dir / kManifestFile)) {
    if (PlanJson(ReadDatasetPlan(dir)) != PlanJson(plan))
      throw Error(fmt::format("{} is a complete dataset of another dataset file: use a new --out",
                              dir.string()));
  } else if (fs::is_regular_file(dir / kPlanFile)) {
    if (ReadFileBytes(dir / kPlanFile) != PlanText(plan))
      throw Error(fmt::format(
          "{} holds shards of another dataset file, or of another vfgrasp version ({}): use a "
          "new --out",
          dir.string(), (dir / kPlanFile).string()));
  } else {
    WriteFileAtomically(dir / kPlanFile, PlanText(plan));
  }
}

fs::path SceneDir(const fs::path& dir, const DatasetPlan& plan, int episode) {
  return dir / plan.split / fmt::format("{:06d}", plan.first_scene_id + episode);
}

fs::path SceneStagingDir(const fs::path& dir, const DatasetPlan& plan, int episode) {
  return dir / plan.split / fmt::format(".{:06d}.partial", plan.first_scene_id + episode);
}

void CommitScene(const fs::path& dir, const DatasetPlan& plan, int episode) {
  const fs::path target = SceneDir(dir, plan, episode);
  std::error_code ec;
  fs::rename(SceneStagingDir(dir, plan, episode), target, ec);
  if (ec)
    throw Error(
        fmt::format("cannot commit scene {}: {} (is another process writing the same "
                    "shard?)",
                    target.string(), ec.message()));
}

bool SceneCommitted(const fs::path& dir, const DatasetPlan& plan, int episode) {
  const fs::path file = SceneDir(dir, plan, episode) / "scene_episode.json";
  if (!fs::is_regular_file(file)) return false;
  try {
    return nlohmann::json::parse(ReadFileBytes(file)).value("episode", -1) == episode;
  } catch (const std::exception&) {
    return false;
  }
}

void RemoveSceneLeftovers(const fs::path& dir, const DatasetPlan& plan, const Shard& shard) {
  for (int e = 0; e < plan.episodes; ++e)
    if (shard.Owns(e)) fs::remove_all(SceneStagingDir(dir, plan, e));
}

bool FinalizeDataset(const fs::path& dir) {
  std::error_code ignored;
  if (fs::is_regular_file(dir / kManifestFile)) {
    fs::remove(dir / kPlanFile, ignored);  // left by a shard that started as another finished
    return true;
  }
  const DatasetPlan plan = ReadDatasetPlan(dir);
  nlohmann::json manifest = plan.manifest_head;
  nlohmann::json episodes = nlohmann::json::array();
  std::int64_t images = 0, truncated = 0;
  for (int e = 0; e < plan.episodes; ++e) {
    if (!SceneCommitted(dir, plan, e)) return false;
    const nlohmann::json scene = ReadJsonFile(SceneDir(dir, plan, e) / "scene_episode.json");
    nlohmann::json line = nlohmann::json::object();
    for (const char* key : kManifestEpisodeKeys) line[key] = scene.at(key);
    episodes.push_back(line);
    images += scene.at("images").get<std::int64_t>();
    truncated += scene.at("truncated_images").get<std::int64_t>();
  }
  manifest["episodes"] = episodes;
  manifest["images"] = images;
  manifest["truncated_images"] = truncated;
  WriteFileAtomically(dir / kManifestFile, manifest.dump(2) + "\n");
  fs::remove(dir / kPlanFile, ignored);
  return true;
}

DatasetFolderState ReadDatasetFolder(const fs::path& dir) {
  DatasetFolderState s;
  s.plan = ReadDatasetPlan(dir);
  s.complete = fs::is_regular_file(dir / kManifestFile);
  for (int e = 0; e < s.plan.episodes; ++e) {
    if (!SceneCommitted(dir, s.plan, e)) {
      s.missing.push_back(e);
      continue;
    }
    s.committed.push_back(e);
    const nlohmann::json scene = ReadJsonFile(SceneDir(dir, s.plan, e) / "scene_episode.json");
    ++s.statuses[scene.value("status", std::string("unknown"))];
  }
  return s;
}

DatasetFolderState MergeDatasetFolders(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) throw Error("merge: no dataset folders given");
  const DatasetPlan plan = ReadDatasetPlan(shards.front());
  for (const fs::path& shard : shards) {
    if (PlanJson(ReadDatasetPlan(shard)) != PlanJson(plan))
      throw Error(fmt::format("merge: {} holds shards of another dataset than {}", shard.string(),
                              shards.front().string()));
    if (fs::exists(out) && fs::equivalent(shard, out)) continue;
    PrepareDatasetFolder(out, plan, [&](const fs::path& d) { CopySharedFiles(shard, d); });
  }
  for (const fs::path& shard : shards) {
    if (fs::equivalent(shard, out)) continue;
    for (int e = 0; e < plan.episodes; ++e) {
      if (!SceneCommitted(shard, plan, e)) continue;
      const fs::path from = SceneDir(shard, plan, e);
      if (SceneCommitted(out, plan, e)) {
        if (ReadFileBytes(from / "scene_episode.json") !=
            ReadFileBytes(SceneDir(out, plan, e) / "scene_episode.json"))
          throw Error(fmt::format("merge: scene {} differs between {} and {}",
                                  from.filename().string(), shard.string(), out.string()));
        continue;
      }
      const fs::path staging = SceneStagingDir(out, plan, e);
      fs::remove_all(staging);
      fs::create_directories(staging.parent_path());
      fs::copy(from, staging, fs::copy_options::recursive);
      CommitScene(out, plan, e);
    }
  }
  FinalizeDataset(out);
  return ReadDatasetFolder(out);
}

}  // namespace vfg::dataset

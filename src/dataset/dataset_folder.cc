#include "dataset/dataset_folder.h"

#include <fmt/format.h>
#include <unistd.h>

#include <set>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/path_name.h"
#include "dataset/episode_record.h"
#include "dataset/scene_writer.h"

namespace vfg::dataset {

namespace fs = std::filesystem;

namespace {

// The manifest fields that depend on the episodes (the rest is the plan's head).
const char* const kEpisodeFields[] = {"episodes", "images", "truncated_images"};

nlohmann::json ReadJsonFile(const fs::path& file) {
  try {
    return nlohmann::json::parse(ReadFileBytes(file));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

// A committed scene's scene_episode.json, read whole from its list (EpisodeResult::Fields): a
// missing key, a wrong type or another layout (schema_version) is an error naming the file.
EpisodeResult ReadSceneEpisode(const fs::path& file) {
  EpisodeResult r;
  RecordFromJson(ReadJsonFile(file), file.string(), r);
  return r;
}

// An episode's line in the manifest: the Essential() fields of its scene_episode.json.
nlohmann::json ManifestLine(const EpisodeResult& r) {
  return RecordToJson(r, RecordPart::kEssential);
}

nlohmann::json PlanJson(const DatasetPlan& p) {
  return {{"episodes", p.episodes},
          {"split", p.split},
          {"first_scene_id", p.first_scene_id},
          {"manifest_head", p.manifest_head}};
}

std::string PlanText(const DatasetPlan& p) { return PlanJson(p).dump(2) + "\n"; }

// A JSON value as a message quotes it (a long one cut).
std::string Quoted(const nlohmann::json& value) {
  const std::string text = value.is_null() ? std::string("nothing") : value.dump();
  return text.size() <= 80 ? text : text.substr(0, 77) + "...";
}

// The first field in which plan `a` (of `a_where`) differs from plan `b`, with both values, e.g.
// "episodes: 4 in X, 6 in Y" ("" if they are the same).
std::string PlanDifference(const DatasetPlan& a, const std::string& a_where, const DatasetPlan& b,
                           const std::string& b_where) {
  // The plan's fields and those of its manifest head, side by side.
  const auto flat = [](const DatasetPlan& p) {
    nlohmann::json j = PlanJson(p);
    if (p.manifest_head.is_object()) {
      j.erase("manifest_head");
      j.update(p.manifest_head);
    }
    return j;
  };
  const nlohmann::json flat_a = flat(a), flat_b = flat(b);
  std::set<std::string> keys;
  for (const auto& [key, value] : flat_a.items()) keys.insert(key);
  for (const auto& [key, value] : flat_b.items()) keys.insert(key);
  for (const std::string& key : keys) {
    const nlohmann::json va = flat_a.value(key, nlohmann::json()),
                         vb = flat_b.value(key, nlohmann::json());
    if (va != vb)
      return fmt::format("{}: {} in {}, {} in {}", key, Quoted(va), a_where, Quoted(vb), b_where);
  }
  return "";
}

DatasetPlan PlanFromManifest(const nlohmann::json& m) {
  DatasetPlan p;
  p.episodes = static_cast<int>(m.at("episodes").size());
  p.split = m.at("split").get<std::string>();
  p.first_scene_id = m.at("first_scene_id").get<int>();
  p.manifest_head = m;
  for (const char* key : kEpisodeFields) p.manifest_head.erase(key);
  return p;
}

// "line N: 'A' there, 'B' in this one": the first line in which texts `there` and `here` differ.
std::string FirstDifferentLine(const std::string& there, const std::string& here) {
  std::istringstream a(there), b(here);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la)),
               more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return "the same lines, other bytes";
    if (!more_a) la = "(end of file)";
    if (!more_b) lb = "(end of file)";
    if (la != lb || !more_a || !more_b) {
      const auto cut = [](const std::string& l) {
        return l.size() <= 60 ? l : l.substr(0, 57) + "...";
      };
      return fmt::format("line {}: '{}' there, '{}' in this one", line, Printable(cut(la)),
                         Printable(cut(lb)));
    }
  }
}

// Moves every file under `from` to the same place under `to`, or checks that the one there
// holds the same bytes.
void InstallOrCheck(const fs::path& from, const fs::path& to) {
  for (const auto& entry : fs::recursive_directory_iterator(from)) {
    if (!entry.is_regular_file()) continue;
    const fs::path target = to / fs::relative(entry.path(), from);
    if (fs::exists(target)) {
      const std::string there = ReadFileBytes(target), here = ReadFileBytes(entry.path());
      if (there != here)
        throw Error(fmt::format(
            "{} differs from what this dataset file writes there ({}): {} holds (shards of) "
            "another dataset or was written by another vfgrasp version; use a new --out",
            target.string(), FirstDifferentLine(there, here), to.string()));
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

// Checks a committed scene as a merge and the manifest read it: scene_episode.json holds the
// fields the manifest takes, and each image map is a JSON object with one entry per image ("0"
// to "N-1", N the episode's images). Throws vfg::Error naming the file.
void CheckScene(const fs::path& scene) {
  const fs::path episode_file = scene / kSceneEpisodeFile;
  const std::int64_t images = ReadSceneEpisode(episode_file).frames;
  if (images < 0) throw Error(fmt::format("{}: images is negative", episode_file.string()));
  for (const char* name : kSceneImageMaps) {
    const fs::path file = scene / name;
    if (!fs::is_regular_file(file)) throw Error(fmt::format("{}: missing", file.string()));
    const nlohmann::json map = ReadJsonFile(file);
    if (!map.is_object() || static_cast<std::int64_t>(map.size()) != images)
      throw Error(fmt::format(
          "{}: expected an object with one entry per image of the scene ({}, "
          "from {}), found {}",
          file.string(), images, kSceneEpisodeFile,
          map.is_object() ? fmt::format("{} entries", map.size()) : std::string(map.type_name())));
    for (std::int64_t id = 0; id < images; ++id)
      if (!map.contains(std::to_string(id)))
        throw Error(fmt::format("{}: no entry for image {}", file.string(), id));
  }
}

}  // namespace

bool IsDatasetFolder(const fs::path& dir) {
  return fs::is_regular_file(dir / kPlanFile) || fs::is_regular_file(dir / kManifestFile);
}

DatasetPlan ReadDatasetPlan(const fs::path& dir) {
  if (fs::is_regular_file(dir / kManifestFile)) {
    try {
      return PlanFromManifest(ReadJsonFile(dir / kManifestFile));
    } catch (const nlohmann::json::exception& e) {
      throw Error(
          fmt::format("{}: not a dataset manifest: {}", (dir / kManifestFile).string(), e.what()));
    }
  }
  if (!fs::is_regular_file(dir / kPlanFile))
    throw Error(fmt::format("{}: not a dataset folder (no {} or {})", dir.string(), kManifestFile,
                            kPlanFile));
  const nlohmann::json j = ReadJsonFile(dir / kPlanFile);
  DatasetPlan p;
  try {
    p.episodes = j.at("episodes").get<int>();
    p.split = j.at("split").get<std::string>();
    p.first_scene_id = j.at("first_scene_id").get<int>();
    p.manifest_head = j.at("manifest_head");
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not a dataset plan: {}", (dir / kPlanFile).string(), e.what()));
  }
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
    if (const DatasetPlan there = ReadDatasetPlan(dir); PlanJson(there) != PlanJson(plan))
      throw Error(fmt::format(
          "{} is a complete dataset of another dataset file ({}): use a new --out", dir.string(),
          PlanDifference(there, (dir / kManifestFile).string(), plan, "this dataset file")));
  } else if (fs::is_regular_file(dir / kPlanFile)) {
    if (ReadFileBytes(dir / kPlanFile) != PlanText(plan)) {
      const DatasetPlan there = ReadDatasetPlan(dir);
      const std::string difference =
          PlanDifference(there, (dir / kPlanFile).string(), plan, "this dataset file");
      throw Error(
          fmt::format("{} holds shards of another dataset ({}): use a new --out", dir.string(),
                      difference.empty() ? (dir / kPlanFile).string() + " is written differently"
                                         : difference));
    }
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
    const EpisodeResult scene = ReadSceneEpisode(SceneDir(dir, plan, e) / kSceneEpisodeFile);
    episodes.push_back(ManifestLine(scene));
    images += scene.frames;
    truncated += scene.truncated_images;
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

void CheckDatasetShards(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) throw Error("merge: no dataset folders given");
  const DatasetPlan plan = ReadDatasetPlan(shards.front());
  std::vector<fs::path> folders = shards;
  if (IsDatasetFolder(out)) folders.push_back(out);
  for (const fs::path& folder : folders) {
    if (const DatasetPlan other = ReadDatasetPlan(folder); PlanJson(other) != PlanJson(plan))
      throw Error(
          fmt::format("merge: {} holds shards of another dataset than {} ({})", folder.string(),
                      shards.front().string(),
                      PlanDifference(other, folder.string(), plan, shards.front().string())));
    for (int e = 0; e < plan.episodes; ++e) {
      if (!SceneCommitted(folder, plan, e)) continue;
      try {
        CheckScene(SceneDir(folder, plan, e));
      } catch (const Error& error) {
        throw Error(fmt::format(
            "merge: {}; nothing was merged (remove {} and run its shard again to regenerate it)",
            error.what(), SceneDir(folder, plan, e).string()));
      }
    }
  }
}

DatasetFolderState MergeDatasetFolders(const std::vector<fs::path>& shards, const fs::path& out,
                                       const std::function<void()>& before_writing) {
  CheckDatasetShards(shards, out);
  if (before_writing) before_writing();
  const DatasetPlan plan = ReadDatasetPlan(shards.front());
  for (const fs::path& shard : shards) {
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

#include "sweep/sweep_results.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "sweep/sweep_runner.h"

namespace vfg::sweep {

namespace fs = std::filesystem;

namespace {

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw vfg::Error(fmt::format("{}: cannot be read", file.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw vfg::Error(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

}  // namespace

std::vector<EpisodeResult> CollectResults(const fs::path& out,
                                          const std::vector<EpisodeSpec>& episodes) {
  std::vector<EpisodeResult> results;
  for (const EpisodeSpec& e : episodes) {
    if (!IsFinished(out, e)) continue;
    const fs::path file = EpisodeDir(out, e.index) / "summary.json";
    EpisodeResult r;
    r.spec = e;
    r.summary = cosim::ReadSummary(ReadJson(file), file.string());
    for (const auto& [t0, t1] : r.summary.outage.unavailable_intervals) {
      r.unavailable_total_s += t1 - t0;
      if (t1 >= r.summary.sim_time_s - 1e-9) {
        r.reacquired = false;
      } else {
        r.reacquire_time_s = std::max(r.reacquire_time_s.value_or(0.0), t1 - t0);
      }
    }
    results.push_back(std::move(r));
  }
  return results;
}

void WriteResultsCsv(const fs::path& file, const std::vector<std::string>& parameters,
                     const std::vector<EpisodeResult>& results) {
  std::string text = RecordCsvHeader<EpisodeResult>(parameters);
  for (const EpisodeResult& r : results) text += RecordCsvRow(r, parameters);
  WriteFileAtomically(file, text);
}

void WriteSweepManifest(const fs::path& out, const SweepConfig& config,
                        const std::vector<EpisodeSpec>& episodes, const std::string& version) {
  nlohmann::json ids = nlohmann::json::array();
  for (const EpisodeSpec& e : episodes) ids.push_back(e.id);
  const nlohmann::json j = {{"name", config.name},
                            {"sweep_file", fs::absolute(config.file).string()},
                            {"base_scenario", fs::absolute(config.base_scenario).string()},
                            {"episodes", ids},
                            {"vfgrasp_version", version}};
  fs::create_directories(out);
  WriteFileAtomically(out / "sweep.json", j.dump(2) + "\n");
}

void CheckShardEpisodes(const std::vector<fs::path>& shards) {
  for (const fs::path& shard : shards) {
    if (!fs::is_directory(shard / "episodes")) continue;
    for (const auto& entry : fs::directory_iterator(shard / "episodes")) {
      // The folders MergeShards copies: not hidden (staging), with a params.json (committed).
      const std::string name = entry.path().filename().string();
      const fs::path params = entry.path() / "params.json", summary = entry.path() / "summary.json";
      if (name.empty() || name[0] == '.' || !fs::exists(params)) continue;
      const auto problem = [&](const fs::path& file, const std::string& why) {
        return vfg::Error(
            fmt::format("merge: {}: {}; nothing was merged (remove {} to run that episode again)",
                        file.string(), why, entry.path().string()));
      };
      try {
        const nlohmann::json p = nlohmann::json::parse(ReadFileBytes(params));
        if (!p.is_object() || !p.contains("id") || !p.at("id").is_string())
          throw problem(params, "not an episode's parameters (no id)");
      } catch (const nlohmann::json::exception& e) {
        throw problem(params, fmt::format("not valid JSON: {}", e.what()));
      }
      if (!fs::is_regular_file(summary)) throw problem(summary, "missing");
      try {
        if (!nlohmann::json::parse(ReadFileBytes(summary)).is_object())
          throw problem(summary, "not an episode's summary (not a JSON object)");
      } catch (const nlohmann::json::exception& e) {
        throw problem(summary, fmt::format("not valid JSON: {}", e.what()));
      }
    }
  }
}

fs::path MergeShards(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) throw vfg::Error("merge: no shard folders given");
  nlohmann::json first;
  for (const fs::path& shard : shards) {
    const nlohmann::json m = ReadJson(shard / "sweep.json");
    if (first.is_null()) first = m;
    if (m["episodes"] != first["episodes"])
      throw vfg::Error(fmt::format("merge: {} is a shard of a different sweep than {}",
                                   shard.string(), shards.front().string()));
  }
  fs::create_directories(out / "episodes");
  for (const fs::path& shard : shards) {
    if (!fs::exists(shard / "episodes")) continue;
    for (const auto& entry : fs::directory_iterator(shard / "episodes")) {
      const std::string name = entry.path().filename().string();
      if (name.empty() || name[0] == '.' || !fs::exists(entry.path() / "params.json")) continue;
      const fs::path target = out / "episodes" / name;
      if (fs::equivalent(fs::absolute(shard), fs::absolute(out))) continue;
      if (fs::exists(target / "params.json")) {
        if (ReadJson(target / "params.json")["id"] != ReadJson(entry.path() / "params.json")["id"])
          throw vfg::Error(fmt::format("merge: episode {} differs between shards", name));
        continue;
      }
      fs::copy(entry.path(), out / "episodes" / fmt::format(".{}.merge", name),
               fs::copy_options::recursive);
      fs::rename(out / "episodes" / fmt::format(".{}.merge", name), target);
    }
  }
  WriteFileAtomically(out / "sweep.json", first.dump(2) + "\n");
  return first["sweep_file"].get<std::string>();
}

}  // namespace vfg::sweep

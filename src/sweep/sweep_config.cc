#include "sweep/sweep_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <unordered_set>

#include "core/config_file_cache.h"
#include "core/path_name.h"
#include "cosim/scenario.h"

namespace vfg::sweep {
namespace {

bool IsDerived(const std::string& name) {
  return name.rfind("outage.", 0) == 0 || name.rfind("frameout.", 0) == 0 ||
         name.rfind("blur.", 0) == 0;
}

const std::set<std::string>& DerivedNames() {
  static const std::set<std::string> names = {
      "outage.onset_s",      "outage.duration_s", "outage.travel_s", "frameout.onset_s",
      "frameout.duration_s", "frameout.turn_s",   "blur.exposure_s"};
  return names;
}

void CheckParameterName(const vfg::ConfigNode& node, const std::string& name) {
  if (IsDerived(name)) {
    node.Require(DerivedNames().count(name) > 0, name,
                 "unknown derived parameter (outage.onset_s|duration_s|travel_s, "
                 "frameout.onset_s|duration_s|turn_s, blur.exposure_s)");
  } else {
    bool ok = !name.empty() && name.front() != '.' && name.back() != '.';
    for (char c : name)
      ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
    node.Require(ok, name, "a parameter is a scenario field path like controller.variant");
  }
}

// Deterministic doubles in [0, 1) from a 64-bit generator (the same on every platform).
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string Number(double v) { return fmt::format("{}", v); }

std::string Vec3(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", Number(v.x()), Number(v.y()), Number(v.z()));
}

SweepBlock ParseBlock(const vfg::ConfigNode& b, std::size_t index) {
  SweepBlock block;
  block.name = b.Get<std::string>("name", fmt::format("block{}", index));
  const std::string name_problem = PathNameProblem(block.name);
  b.Require(name_problem.empty(), "name", name_problem + " (it names the block's report figure)");
  if (auto grid = b.MaybeChild("grid")) {
    for (const std::string& name : grid->Keys()) {
      CheckParameterName(*grid, name);
      const YAML::Node values = grid->GetRaw(name);
      grid->Require(values.IsSequence() && values.size() > 0, name,
                    "a grid axis is a non-empty list of values");
      std::vector<std::string> v;
      for (const YAML::Node& x : values) v.push_back(vfg::ConfigNode::ToFlowYaml(x));
      block.grid.emplace_back(name, v);
    }
    grid->Finish();
  }
  if (auto r = b.MaybeChild("random")) {
    block.samples = r->Get<int>("samples");
    r->Require(block.samples >= 1 && block.samples <= 100000, "samples", "must be in [1, 100000]");
    block.seed = static_cast<std::uint64_t>(r->Get<std::int64_t>("seed", 1));
    const vfg::ConfigNode params = r->Child("parameters");
    for (const std::string& name : params.Keys()) {
      CheckParameterName(params, name);
      const vfg::ConfigNode p = params.Child(name);
      RandomParameter rp;
      rp.name = name;
      const int kinds = p.Has("uniform") + p.Has("log_uniform") + p.Has("choice");
      params.Require(kinds == 1, name,
                     "give exactly one of uniform: [lo, hi], log_uniform: [lo, hi], choice: [...]");
      if (p.Has("choice")) {
        rp.kind = RandomParameter::Kind::kChoice;
        const YAML::Node c = p.GetRaw("choice");
        p.Require(c.IsSequence() && c.size() > 0, "choice", "must be a non-empty list");
        for (const YAML::Node& x : c) rp.choices.push_back(vfg::ConfigNode::ToFlowYaml(x));
      } else {
        const bool log = p.Has("log_uniform");
        rp.kind = log ? RandomParameter::Kind::kLogUniform : RandomParameter::Kind::kUniform;
        const char* key = log ? "log_uniform" : "uniform";
        const std::vector<double> range = p.Get<std::vector<double>>(key);
        p.Require(range.size() == 2 && range[0] <= range[1], key,
                  "must be [low, high] with low <= high");
        p.Require(!log || range[0] > 0.0, key, "log_uniform needs low > 0");
        rp.low = range[0];
        rp.high = range[1];
      }
      p.Finish();
      block.random.push_back(rp);
    }
    params.Finish();
    r->Finish();
  }
  std::set<std::string> seen;
  for (const auto& [name, values] : block.grid) seen.insert(name);
  for (const RandomParameter& rp : block.random)
    b.Require(seen.insert(rp.name).second, "random",
              fmt::format("parameter '{}' is both on the grid and random", rp.name));
  b.Finish();
  return block;
}

// The scenario overrides of one episode: fixed ones, the derived occluder / camera path, the rest.
std::vector<std::string> Overrides(const SweepConfig& c,
                                   const std::vector<std::pair<std::string, std::string>>& params) {
  std::vector<std::string> out;
  for (const auto& [k, v] : c.fixed) out.push_back(k + "=" + v);
  std::map<std::string, double> derived;
  for (const auto& [name, value] : params) {
    if (IsDerived(name))
      derived[name] = YAML::Load(value).as<double>();
    else
      out.push_back(name + "=" + value);
  }
  const auto get = [&](const char* name, double fallback) {
    const auto it = derived.find(name);
    return it == derived.end() ? fallback : it->second;
  };
  const bool outage = derived.count("outage.onset_s") || derived.count("outage.duration_s") ||
                      derived.count("outage.travel_s");
  if (outage) {
    const OutageTemplate& o = c.outage;
    const double t0 = get("outage.onset_s", o.onset_s), d = get("outage.duration_s", o.duration_s),
                 tr = get("outage.travel_s", o.travel_s);
    out.push_back(fmt::format(
        "occluders=[{{name: plate, size: {}, color: [0.25, 0.28, 0.32], path: [{{t: {}, position: "
        "{}}}, {{t: {}, position: {}}}, {{t: {}, position: {}}}, {{t: {}, position: {}}}]}}]",
        Vec3(o.size), Number(std::max(0.0, t0 - tr)), Vec3(o.out_before), Number(t0 > tr ? t0 : tr),
        Vec3(o.covering), Number(std::max(t0, tr) + d), Vec3(o.covering),
        Number(std::max(t0, tr) + d + tr), Vec3(o.out_after)));
  }
  const bool frameout = derived.count("frameout.onset_s") || derived.count("frameout.duration_s") ||
                        derived.count("frameout.turn_s");
  if (frameout) {
    const FrameoutTemplate& f = c.frameout;
    const double t0 = get("frameout.onset_s", f.onset_s),
                 d = get("frameout.duration_s", f.duration_s),
                 tr = get("frameout.turn_s", f.turn_s);
    out.push_back(fmt::format(
        "camera.look_at_path=[{{t: 0, look_at: {}}}, {{t: {}, look_at: {}}}, {{t: {}, look_at: "
        "{}}}, {{t: {}, look_at: {}}}, {{t: {}, look_at: {}}}]",
        Vec3(f.look_at), Number(t0), Vec3(f.look_at), Number(t0 + tr), Vec3(f.away),
        Number(t0 + tr + d), Vec3(f.away), Number(t0 + 2 * tr + d), Vec3(f.look_at)));
  }
  if (derived.count("blur.exposure_s")) {
    const double e = derived["blur.exposure_s"];
    out.push_back(fmt::format("camera.timing.exposure_s={}", Number(e)));
    out.push_back(fmt::format("camera.realism.blur_subframes={}", e > 0 ? 4 : 1));
  }
  return out;
}

// 64-bit FNV-1a over a list of strings (each ended by a byte no UTF-8 text holds).
class Fnv {
 public:
  Fnv& Mix(const std::string& s) {
    for (unsigned char ch : s) h_ = (h_ ^ ch) * 1099511628211ULL;
    h_ = (h_ ^ 0xff) * 1099511628211ULL;
    return *this;
  }
  std::string Hex() const { return fmt::format("{:016x}", h_); }

 private:
  std::uint64_t h_ = 1469598103934665603ULL;
};

// The id of vfgrasp before content ids: the base's path as spelled, then the overrides.
std::string PathId(const std::string& base, const std::vector<std::string>& overrides) {
  Fnv h;
  h.Mix(base);
  for (const std::string& o : overrides) h.Mix(o);
  return h.Hex();
}

// The id of an episode: the scheme, a digest of the base scenario's content, the overrides.
std::string ContentId(const std::string& base_digest, const std::vector<std::string>& overrides) {
  Fnv h;
  h.Mix(fmt::format("vfgrasp episode id {}", kEpisodeIdScheme)).Mix(base_digest);
  for (const std::string& o : overrides) h.Mix(o);
  return h.Hex();
}

void SetIds(const SweepConfig& c, const std::string& base_digest, EpisodeSpec* e) {
  e->id = ContentId(base_digest, e->overrides);
  e->legacy_ids.clear();
  for (const std::string& base : c.legacy_bases)
    e->legacy_ids.push_back(PathId(base, e->overrides));
}

// The spellings of the base's path that path-based ids hashed: the base beside the sweep file as
// given, as absolute and normalised (a Slurm job script's), and relative to the current folder.
std::vector<std::string> LegacyBases(const std::filesystem::path& file, const std::string& raw) {
  namespace fs = std::filesystem;
  std::vector<fs::path> sweep_files = {file};
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (!ec) {
    sweep_files.push_back(cwd / file);
    sweep_files.push_back((cwd / file).lexically_normal());
    sweep_files.push_back((cwd / file).lexically_normal().lexically_relative(cwd));
  }
  std::vector<std::string> out;
  for (const fs::path& f : sweep_files) {
    const std::string base = fs::path(raw).is_absolute() ? raw : (f.parent_path() / raw).string();
    if (std::find(out.begin(), out.end(), base) == out.end()) out.push_back(base);
  }
  return out;
}

// A count of episodes: whole up to 1e15, then like 1.2e+20.
std::string CountText(double n) {
  return n < 1e15 ? fmt::format("{:.0f}", n) : fmt::format("{:.3g}", n);
}

// Refuses a sweep of more than kMaxSweepEpisodes, from the blocks' sizes alone.
void CheckEpisodeCount(const vfg::ConfigNode& root, const SweepConfig& c) {
  const double total = CountEpisodes(c);
  if (total <= static_cast<double>(kMaxSweepEpisodes)) return;
  std::string blocks;
  for (const SweepBlock& b : c.blocks) {
    double cells = 1.0;
    for (const auto& [name, values] : b.grid)
      cells = std::min(1e300, cells * static_cast<double>(values.size()));
    blocks += fmt::format("{}'{}': {} grid cells x {} samples", blocks.empty() ? "" : ", ", b.name,
                          CountText(cells), b.samples);
  }
  root.Fail("blocks", fmt::format("the sweep has {} episodes (block {}), more than the {} a sweep "
                                  "may have: split it into several sweep files",
                                  CountText(total), blocks, kMaxSweepEpisodes));
}

// Every distinct set of overrides must make a valid scenario: each is checked once, with the base
// and its camera, tag and vision files parsed once (ConfigFileCache); a set that fails is loaded
// again without the cache, for a message with its lines. Errors name the block's line and the
// first episode with that set.
void CheckEpisodes(const SweepConfig& c, const std::map<std::string, int>& block_lines) {
  const auto check = [&](const EpisodeSpec& e) {
    const int line = block_lines.at(e.block);
    std::vector<vfg::ConfigOverride> overrides;
    for (const std::string& o : e.overrides)
      overrides.push_back({o, fmt::format("{}:{} (block '{}', episode {})", c.file.string(), line,
                                          e.block, e.index)});
    try {
      cosim::LoadScenario(c.base_scenario, overrides);
    } catch (const vfg::ConfigError& err) {
      throw vfg::ConfigError(
          c.file.string(), line, fmt::format("blocks.{}", e.block),
          fmt::format("episode {} is not a valid scenario: {}", e.index, err.what()));
    }
  };
  const std::vector<EpisodeSpec> episodes = EnumerateEpisodes(c);
  std::unordered_set<std::string> checked;
  for (std::size_t next = 0; next < episodes.size();) {
    std::optional<std::size_t> failed;
    {
      const vfg::ConfigFileCache cache;
      vfg::ConfigNode::LoadFile(c.base_scenario);  // into the cache
      for (std::size_t i = next; i < episodes.size() && !failed; ++i) {
        std::string key;
        for (const std::string& o : episodes[i].overrides) key += o + '\0';
        if (!checked.insert(key).second) continue;
        try {
          check(episodes[i]);
        } catch (const vfg::ConfigError&) {
          failed = i;
        }
      }
    }
    if (!failed) return;
    check(episodes[*failed]);  // throws, with the lines (the same content as the cached copy)
    next = *failed + 1;
  }
}

}  // namespace

SweepConfig LoadSweepConfig(const std::filesystem::path& file) {
  const vfg::ConfigNode root = vfg::ConfigNode::LoadFile(file);
  SweepConfig c;
  c.file = file;
  c.name = root.Get<std::string>("name");
  const std::string name_problem = PathNameProblem(c.name);
  root.Require(name_problem.empty(), "name", name_problem + " (it names the output folder)");
  c.base_scenario = root.GetExistingFile("base");
  if (auto f = root.MaybeChild("fixed")) {
    for (const std::string& key : f->Keys()) {
      CheckParameterName(*f, key);
      f->Require(!IsDerived(key), key, "derived parameters belong on a grid or in random");
      c.fixed.emplace_back(key, vfg::ConfigNode::ToFlowYaml(f->GetRaw(key)));
    }
    f->Finish();
  }
  if (auto o = root.MaybeChild("outage")) ReadFields(*o, c.outage);
  if (auto f = root.MaybeChild("frameout")) ReadFields(*f, c.frameout);
  if (auto s = root.MaybeChild("smoke")) ReadFields(*s, c.smoke);
  const std::vector<vfg::ConfigNode> blocks = root.Children("blocks");
  root.Require(!blocks.empty(), "blocks", "a sweep needs at least one block");
  std::set<std::string> names;
  std::map<std::string, int> block_lines;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    c.blocks.push_back(ParseBlock(blocks[i], i));
    blocks[i].Require(names.insert(c.blocks.back().name).second, "name", "block names must differ");
    block_lines[c.blocks.back().name] = blocks[i].line();
  }
  root.Finish();

  c.base_content = vfg::ConfigNode::ToFlowYaml(vfg::ConfigNode::LoadFile(c.base_scenario).yaml());
  c.legacy_bases = LegacyBases(file, root.Get<std::string>("base"));
  CheckEpisodeCount(root, c);
  CheckEpisodes(c, block_lines);
  return c;
}

double CountEpisodes(const SweepConfig& config) {
  double total = 0.0;
  for (const SweepBlock& b : config.blocks) {
    double cells = static_cast<double>(b.samples);
    for (const auto& [name, values] : b.grid)
      cells = std::min(1e300, cells * static_cast<double>(values.size()));
    total = std::min(1e300, total + cells);
  }
  return total;
}

std::vector<EpisodeSpec> EnumerateEpisodes(const SweepConfig& config) {
  if (CountEpisodes(config) > static_cast<double>(kMaxSweepEpisodes))
    throw vfg::Error(
        fmt::format("{}: more than {} episodes", config.file.string(), kMaxSweepEpisodes));
  const std::string base_digest = Fnv().Mix(config.base_content).Hex();
  std::vector<EpisodeSpec> out;
  for (const SweepBlock& b : config.blocks) {
    std::mt19937_64 rng(b.seed);
    std::size_t cells = 1;
    for (const auto& [name, values] : b.grid) cells *= values.size();
    for (int s = 0; s < b.samples; ++s) {
      std::vector<std::pair<std::string, std::string>> drawn;
      for (const RandomParameter& rp : b.random) {
        std::string v;
        switch (rp.kind) {
          case RandomParameter::Kind::kUniform:
            v = Number(rp.low + Unit(rng) * (rp.high - rp.low));
            break;
          case RandomParameter::Kind::kLogUniform:
            v = Number(
                std::exp(std::log(rp.low) + Unit(rng) * (std::log(rp.high) - std::log(rp.low))));
            break;
          case RandomParameter::Kind::kChoice:
            v = rp.choices[rng() % rp.choices.size()];
            break;
        }
        drawn.emplace_back(rp.name, v);
      }
      for (std::size_t cell = 0; cell < cells; ++cell) {
        EpisodeSpec e;
        e.index = static_cast<int>(out.size());
        e.block = b.name;
        // Mixed-radix digits of `cell`, the last axis fastest.
        std::vector<std::pair<std::string, std::string>> grid_values(b.grid.size());
        std::size_t rest = cell;
        for (std::size_t a = b.grid.size(); a-- > 0;) {
          const auto& [name, values] = b.grid[a];
          grid_values[a] = {name, values[rest % values.size()]};
          rest /= values.size();
        }
        e.parameters = grid_values;
        e.parameters.insert(e.parameters.end(), drawn.begin(), drawn.end());
        e.overrides = Overrides(config, e.parameters);
        SetIds(config, base_digest, &e);
        out.push_back(std::move(e));
      }
    }
  }
  return out;
}

std::vector<EpisodeSpec> SmokeEpisodes(const SweepConfig& config) {
  const std::vector<EpisodeSpec> all = EnumerateEpisodes(config);
  std::vector<EpisodeSpec> out;
  const int n = std::min<int>(config.smoke.episodes, static_cast<int>(all.size()));
  for (int k = 0; k < n; ++k) {
    EpisodeSpec e = all[static_cast<std::size_t>(k) * all.size() / n];
    e.overrides.push_back(fmt::format("duration_s={}", Number(config.smoke.duration_s)));
    SetIds(config, Fnv().Mix(config.base_content).Hex(), &e);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<std::string> ParameterNames(const std::vector<EpisodeSpec>& episodes) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const EpisodeSpec& e : episodes)
    for (const auto& [name, value] : e.parameters)
      if (seen.insert(name).second) names.push_back(name);
  return names;
}

}  // namespace vfg::sweep

#include "sweep/sweep_config.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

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

std::string HashId(const std::string& base, const std::vector<std::string>& overrides) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  const auto mix = [&](const std::string& s) {
    for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ULL;
    h = (h ^ 0xff) * 1099511628211ULL;
  };
  mix(base);
  for (const std::string& o : overrides) mix(o);
  return fmt::format("{:016x}", h);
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

  // Every episode must be a valid scenario: check them all now, before anything runs. Its
  // overrides come from the sweep file (the fixed ones and its block).
  for (const EpisodeSpec& e : EnumerateEpisodes(c)) {
    const int line = block_lines[e.block];
    std::vector<vfg::ConfigOverride> overrides;
    for (const std::string& o : e.overrides)
      overrides.push_back({o, fmt::format("{}:{} (block '{}', episode {})", file.string(), line,
                                          e.block, e.index)});
    try {
      cosim::LoadScenario(c.base_scenario, overrides);
    } catch (const vfg::ConfigError& err) {
      throw vfg::ConfigError(
          file.string(), line, fmt::format("blocks.{}", e.block),
          fmt::format("episode {} is not a valid scenario: {}", e.index, err.what()));
    }
  }
  return c;
}

std::vector<EpisodeSpec> EnumerateEpisodes(const SweepConfig& config) {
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
        e.id = HashId(config.base_scenario.string(), e.overrides);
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
    e.id = HashId(config.base_scenario.string(), e.overrides);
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

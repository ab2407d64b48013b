#include "app/bench_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "app/machine.h"
#include "app/output_dir.h"
#include "app/version.h"
#include "cosim/episode.h"

namespace vfg::app {

namespace {
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int BenchSimCommand(const BenchSimOptions& options) {
  cosim::Scenario scenario = cosim::LoadScenario(options.scenario);
  scenario.duration_s = options.duration_s;
  std::vector<double> rtf, steps_per_s;
  fmt::print("bench sim: {} for {:.1f} s simulated, {} repeats, dt = {} s, control {} Hz, "
             "solver {}\n",
             scenario.name, scenario.duration_s, options.repeat, scenario.physics.dt_s,
             scenario.controller.rate_hz, sim::ToString(scenario.physics.solver));
  std::string last_status;
  for (int r = 0; r < options.repeat; ++r) {
    cosim::Episode episode(scenario);
    const cosim::EpisodeSummary s = episode.Run(nullptr);
    rtf.push_back(s.real_time_factor);
    steps_per_s.push_back(static_cast<double>(s.physics_steps) / s.wall_time_s);
    last_status = cosim::ToString(s.status);
    fmt::print("  repeat {}: {:.0f} physics+control steps/s, real-time factor {:.2f} ({})\n", r + 1,
               steps_per_s.back(), rtf.back(), last_status);
  }
  const double med_rtf = Median(rtf), med_steps = Median(steps_per_s);
  fmt::print("median: {:.0f} steps/s, real-time factor {:.2f}x on one core ({})\n", med_steps,
             med_rtf, MachineDescription());
  if (options.out) {
    StagedOutputDir staging(*options.out);
    nlohmann::json j = {{"benchmark", "sim"},
                        {"scenario", scenario.name},
                        {"sim_seconds_per_repeat", scenario.duration_s},
                        {"repeats", options.repeat},
                        {"dt_s", scenario.physics.dt_s},
                        {"control_rate_hz", scenario.controller.rate_hz},
                        {"median_steps_per_s", med_steps},
                        {"median_real_time_factor", med_rtf},
                        {"real_time_factors", rtf},
                        {"status", last_status},
                        {"machine", MachineDescription()},
                        {"vfgrasp_version", VersionString()}};
    std::ofstream(staging.path() / "bench_sim.json") << j.dump(2) << '\n';
    staging.Commit();
  }
  return 0;
}

}  // namespace vfg::app

// Loading a scenario under a ConfigFileCache (a sweep checking its episodes reads each part of
// the scenario once per distinct overrides of that part) accepts and refuses exactly what a
// plain load does, and gives the same scenario.

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "core/config_file_cache.h"
#include "cosim/scenario.h"
#include "cosim/summary_json.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

// The scenario's echo, or nullopt when it is refused.
std::optional<std::string> Load(const std::vector<std::string>& overrides) {
  try {
    return ScenarioToJson(
               LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml", overrides))
        .dump();
  } catch (const ConfigError&) {
    return std::nullopt;
  }
}

TEST(ScenarioCache, AcceptsAndRefusesWhatAPlainLoadDoes) {
  // In this order under one cache: parts seen alone, then together (assembled from remembered
  // parts), rules across parts, unknown keys after their part was accepted, override order.
  const std::vector<std::vector<std::string>> variants = {
      {},
      {"controller.variant=hold_last"},
      {"camera.realism.noise_sigma=0.5"},
      {"controller.variant=hold_last", "camera.realism.noise_sigma=0.5"},
      {"controller.rate_hz=500"},
      {"output.trace_rate_hz=800"},
      {"controller.rate_hz=500", "output.trace_rate_hz=800"},  // trace faster than control
      {"controller.rate_hz=500", "output.trace_rate_hz=400"},
      {"camera.realism.noise_sigma=0.7", "bogus=1"},
      {"camera.realism.noise_sigma=0.7"},
      {"camera.realism.noise_sigma=0.7", "bogus=1"},
      {"controller.bogus=1"},
      {"controller.bogus=1", "controller.variant=hold_last"},
      {"controller.K_p=5", "controller.K_p=6"},
      {"controller.K_p=6", "controller.K_p=5"},
      {"occluders=[]", "camera.realism.noise_sigma=0.5"},
      {"occluders=[]", "controller.variant=hold_last", "camera.realism.noise_sigma=0.5"},
      {"initial_state.q_arm=[0, 0, 0]"},
      {"scene.light_intensity=0.5", "controller.variant=hold_last"},
      {"scene.light_intensity=-1", "controller.variant=hold_last"},
      {"controller.variant=hold_last", "camera.realism.noise_sigma=0.5"},
  };
  std::vector<std::optional<std::string>> cached;
  {
    const ConfigFileCache cache;
    for (const auto& v : variants) cached.push_back(Load(v));
  }
  int refused = 0;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::optional<std::string> plain = Load(variants[i]);
    refused += !plain;
    ASSERT_EQ(cached[i].has_value(), plain.has_value()) << "variant " << i;
    if (plain) {
      EXPECT_EQ(*cached[i], *plain) << "variant " << i;
    }
  }
  EXPECT_EQ(refused, 7);              // the variants above that break a rule
  EXPECT_NE(cached[14], cached[13]);  // the last override of a key wins
}

}  // namespace
}  // namespace vfg::cosim

#pragma once
// Shared fixtures of the episode tests: the shipped scenarios, shortened, and outputs that keep
// a trace.

#include <string>

#include "cosim/episode.h"
#include "support/paper_fixture.h"

namespace vfg::testing {

/// experiments/<name>, run for `duration_s`.
inline cosim::Scenario Shipped(const std::string& name, double duration_s) {
  cosim::Scenario s = cosim::LoadScenario(SourceRoot() / "experiments" / name);
  s.duration_s = duration_s;
  return s;
}

/// Outputs that fill `trace` and nothing else.
inline cosim::EpisodeOutputs TraceTo(cosim::Trace* trace) {
  cosim::EpisodeOutputs out;
  out.trace = trace;
  return out;
}

}  // namespace vfg::testing

#pragma once
// Waiting for what another process or thread does: poll until it has happened, never sleep a
// fixed time and assume it has. The timeout only bounds a hang; a passing test never waits for
// it, and a failing one says what did not happen.

#include <chrono>
#include <functional>
#include <thread>

namespace vfg::testing {

/// Checks `condition` every few milliseconds until it holds (true) or `timeout` has passed
/// (false, after a last check).
inline bool PollUntil(const std::function<bool()>& condition,
                      std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace vfg::testing

#pragma once
// A progress display on stderr: one "\r"-updated line on a terminal, a plain line per tenth of
// the work otherwise (logs stay readable). Silenced by --quiet.

#include <chrono>
#include <string>

namespace vfg::run {

class ProgressLine {
 public:
  /// `label` prefixes the line; `total` is the amount of work (e.g. simulated seconds).
  ProgressLine(std::string label, double total, bool enabled);
  ~ProgressLine();

  /// Reports `done` of `total`, with an optional extra note (e.g. "2 failed").
  void Update(double done, const std::string& note = "");
  /// Ends the line (prints a newline once).
  void Finish();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool interactive_;
  bool open_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace vfg::run

#include "run/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace vfg::run {

ProgressLine::ProgressLine(std::string label, double total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      interactive_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::Update(double done, const std::string& note) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ > 0 ? std::min(1.0, done / total_) : 1.0;
  // In a log file (not a terminal) print a plain line at every tenth of the work only.
  const int decile = static_cast<int>(fraction * 10.0);
  if (!interactive_ && decile <= last_decile_) return;
  last_decile_ = decile;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  const int width = 24;
  const int filled = static_cast<int>(fraction * width);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  std::fprintf(stderr, "%s%s [%s] %5.1f%%  %s  elapsed %.0f s  ETA %.0f s%s",
               interactive_ ? "\r" : "", label_.c_str(), bar.c_str(), 100.0 * fraction,
               note.c_str(), elapsed, eta, interactive_ ? "   " : "\n");
  std::fflush(stderr);
  open_ = interactive_;
}

void ProgressLine::Finish() {
  if (open_) std::fputc('\n', stderr);
  open_ = false;
}

}  // namespace vfg::run

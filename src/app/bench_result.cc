#include "app/bench_result.h"

#include <fstream>

#include "app/machine.h"
#include "core/error.h"
#include "core/files.h"
#include "run/version.h"

namespace vfg::app {

void CheckBenchOut(const std::optional<std::filesystem::path>& out, const run::OutputKind& kind) {
  if (out) run::CheckOutputTarget(run::NormalizeOutputPath(*out), kind, false);
}

std::filesystem::path WriteBenchResult(
    const std::filesystem::path& out, const run::OutputKind& kind, const std::string& benchmark,
    nlohmann::json figures, const std::function<void(const std::filesystem::path&)>& also) {
  run::StagedOutputDir staging(out, kind);
  if (!benchmark.empty()) figures["benchmark"] = benchmark;
  figures["machine"] = MachineDescription();
  figures["vfgrasp_version"] = run::VersionString();
  const std::filesystem::path file = staging.path() / kind.signature_file;
  std::ofstream stream(file);
  stream << figures.dump(2) << '\n';
  stream.close();
  if (!stream) throw vfg::Error(vfg::WriteFailure(file));
  if (also) also(staging.path());
  staging.Commit();
  return staging.target();
}

}  // namespace vfg::app

#include "app/bench_decompose_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <system_error>
#include <vector>

#include "app/bench_result.h"
#include "app/cli.h"
#include "core/error.h"
#include "core/mesh_import.h"
#include "model/mass_properties.h"
#include "model/mesh_checks.h"
#include "model/object_urdf.h"
#include "sim/decomposition_cache.h"

namespace vfg::app {
namespace fs = std::filesystem;
namespace {

const run::OutputKind kBenchDecompose{"bench decompose", "bench_decompose.json"};

// The object's mesh [m], checked to be a closed solid (HACD needs one).
model::TriangleMesh LoadObjectMesh(const fs::path& object, const std::string& units) {
  model::TriangleMesh mesh;
  std::string file = object.string();
  if (object.extension() != ".urdf") {
    mesh = model::LoadScaledMesh(object, Eigen::Vector3d::Constant(LengthUnitScale(units)));
  } else {
    const model::ObjectUrdf u = model::ReadObjectUrdf(object);
    file = u.mesh_file.string();
    mesh = model::LoadScaledMesh(u.mesh_file, u.mesh_scale);
  }
  model::CheckSolidMesh(mesh, model::MassSource::Density(model::kDefaultDensity), file);
  return mesh;
}

// Median wall time of `repeat` calls of `f` [s].
template <class F>
double MedianSeconds(int repeat, F&& f) {
  std::vector<double> s;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(s.begin(), s.end());
  return s[s.size() / 2];
}

void BindBenchDecomposeOptions(CLI::App* cmd, BenchDecomposeOptions* o) {
  cmd->add_option("object", o->object, "A one-link URDF or a mesh file")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--units", o->units,
                  fmt::format("Units of a mesh file's coordinates ({})", LengthUnitNames()))
      ->capture_default_str()
      ->check(LengthUnit());
  cmd->add_option("--repeat", o->repeat, "Decompositions timed (the median is printed)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Folder for bench_decompose.json");
}

}  // namespace

int BenchDecomposeCommand(const BenchDecomposeOptions& o) {
  CheckBenchOut(o.out, kBenchDecompose);
  const model::TriangleMesh mesh = LoadObjectMesh(o.object, o.units);
  sim::ObjectCollision c;
  const double compute_s =
      MedianSeconds(o.repeat, [&] { c = sim::ComputeObjectCollision(mesh, {}); });
  // The cache: one write, then `repeat` reads, in a private folder removed afterwards.
  const fs::path cache = fs::temp_directory_path() / fmt::format("vfg_bench_cache_{}", ::getpid());
  sim::CachedObjectCollision(mesh, {}, cache);
  const double read_s =
      MedianSeconds(o.repeat, [&] { sim::CachedObjectCollision(mesh, {}, cache); });
  std::error_code ignored;
  fs::remove_all(cache, ignored);
  std::printf("%s: %zu triangles; %s\n", o.object.string().c_str(), mesh.triangles.size(),
              sim::DescribeCollision(c).c_str());
  std::printf("decomposition: %.4f s (median of %d); from the cache: %.6f s\n", compute_s, o.repeat,
              read_s);
  if (o.out)
    WriteBenchResult(*o.out, kBenchDecompose, "decompose",
                     {{"object", o.object.string()},
                      {"triangles", mesh.triangles.size()},
                      {"convex", c.convex},
                      {"pieces", c.pieces.size()},
                      {"hull_to_mesh_volume", c.VolumeRatio()},
                      {"repeats", o.repeat},
                      {"median_decomposition_s", compute_s},
                      {"median_cache_read_s", read_s}});
  return 0;
}

void AddBenchDecomposeCommand(CLI::App& bench, CommandRun* chosen) {
  AddCommand(bench, "decompose",
             "Time of a non-convex mesh's convex decomposition (HACD) and of its cache read",
             BindBenchDecomposeOptions, BenchDecomposeCommand, chosen);
}

}  // namespace vfg::app

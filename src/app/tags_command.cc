#include "app/tags_command.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/tags_placement.h"
#include "core/error.h"
#include "core/mesh_import.h"
#include "model/mesh_checks.h"
#include "model/object_model.h"
#include "model/object_urdf.h"
#include "sim/decomposition_cache.h"

namespace vfg::app {

namespace fs = std::filesystem;

namespace {

// The object as read: its mesh (in metres), where its mass comes from, and a URDF's inertial.
struct LoadedObject {
  model::TriangleMesh mesh;
  std::string mesh_file;
  model::MassSource source;
  std::string source_text;  ///< where the mass came from, for the report
  std::optional<model::FullMassProperties> urdf_inertial;  ///< in the mesh frame
};

bool IsUrdf(const fs::path& file) { return file.extension() == ".urdf"; }

// --density / --mass, else a URDF's <inertial> mass, else the default density.
void ChooseMass(const TagsOptions& o, LoadedObject* obj) {
  if (o.mass) {
    obj->source = model::MassSource::Mass(*o.mass);
    obj->source_text = "--mass";
  } else if (o.density || !obj->urdf_inertial) {
    const double rho = o.density.value_or(model::kDefaultDensity);
    obj->source = model::MassSource::Density(rho);
    obj->source_text = fmt::format("density {:g} kg/m^3{}", rho, o.density ? "" : " (default)");
  } else {
    obj->source = model::MassSource::Mass(obj->urdf_inertial->mass);
    obj->source_text = "the URDF's <inertial>";
  }
}

LoadedObject Load(const TagsOptions& o) {
  LoadedObject obj;
  if (IsUrdf(o.object)) {
    const model::ObjectUrdf u = model::ReadObjectUrdf(o.object);
    obj.mesh_file = u.mesh_file.string();
    obj.mesh = model::LoadScaledMesh(u.mesh_file, u.mesh_scale);
    obj.urdf_inertial = u.inertial;
  } else {
    obj.mesh_file = o.object.string();
    obj.mesh = model::LoadScaledMesh(o.object, Eigen::Vector3d::Constant(LengthUnitScale(o.units)));
  }
  ChooseMass(o, &obj);
  return obj;
}

std::string Vec(const Eigen::Vector3d& v, const char* format = "{:.6g}") {
  return fmt::format("({}, {}, {})", fmt::format(fmt::runtime(format), v.x()),
                     fmt::format(fmt::runtime(format), v.y()),
                     fmt::format(fmt::runtime(format), v.z()));
}

void PrintMatrix(const char* title, const Eigen::Matrix3d& M) {
  std::printf("%s\n", title);
  for (int r = 0; r < 3; ++r)
    std::printf("  %s\n",
                fmt::format("{:13.6e} {:13.6e} {:13.6e}", M(r, 0), M(r, 1), M(r, 2)).c_str());
}

// How the physics collides the object: its hull, or its convex pieces and how well they fit.
void PrintCollision(const model::TriangleMesh& mesh) {
  const fs::path cache = sim::DefaultDecompositionCacheDir();
  sim::CollisionSource source;
  const sim::ObjectCollision c =
      sim::CachedObjectCollision(mesh, sim::DecompositionParams{}, cache, &source);
  std::printf("collision: %s", sim::DescribeCollision(c).c_str());
  if (source == sim::CollisionSource::kConvex)
    std::printf(" (the mesh is its own hull)\n");
  else
    std::printf(" (HACD's convex decomposition, %s %s)\n",
                source == sim::CollisionSource::kCache ? "read from" : "computed and cached in",
                cache.string().c_str());
}

// The body frame vfgrasp uses (principal at the COM, model::PrincipalFrame) against the mesh
// frame, and the <inertial> that describes the mesh there.
void PrintFrame(const model::MeshMassProperties& p, double radius) {
  const Eigen::Matrix3d& I = p.inertia_com;
  const Eigen::Isometry3d X_FO = model::PrincipalFrame({p.mass, p.com, I}, radius);
  if (X_FO.matrix() == Eigen::Matrix4d::Identity())
    std::printf("body frame: the mesh frame (principal at the centre of mass)\n");
  else
    PrintMatrix(fmt::format("body frame: at the centre of mass, axes (columns, mesh frame) turned "
                            "by {:.6g} deg from the mesh's:",
                            Eigen::AngleAxisd(X_FO.linear()).angle() * 180.0 / M_PI)
                    .c_str(),
                X_FO.linear());
  std::printf("URDF inertial (mesh frame):\n  %s\n",
              fmt::format("<inertial><origin xyz=\"{:.9g} {:.9g} {:.9g}\" rpy=\"0 0 0\"/><mass "
                          "value=\"{:.9g}\"/><inertia ixx=\"{:.9g}\" ixy=\"{:.9g}\" ixz=\"{:.9g}\" "
                          "iyy=\"{:.9g}\" iyz=\"{:.9g}\" izz=\"{:.9g}\"/></inertial>",
                          p.com.x(), p.com.y(), p.com.z(), p.mass, I(0, 0), I(0, 1), I(0, 2),
                          I(1, 1), I(1, 2), I(2, 2))
                  .c_str());
}

void PrintUrdfComparison(const model::FullMassProperties& u, const model::MeshMassProperties& p,
                         double radius) {
  const Eigen::Matrix3d I_mesh = u.mass / p.mass * p.inertia_com;  // the mesh at the URDF's mass
  std::printf("URDF <inertial>: mass %.6g kg, COM %s m\n", u.mass, Vec(u.com).c_str());
  PrintMatrix("  inertia about its COM [kg m^2] (mesh axes):", u.inertia_com);
  std::printf(
      "  against the mesh at that mass: COM %.3f %% of the bounding radius apart, inertia "
      "%.3f %% apart\n",
      100 * (p.com - u.com).norm() / radius, 100 * (I_mesh - u.inertia_com).norm() / I_mesh.norm());
}

void PrintReport(const TagsOptions& o, const LoadedObject& obj,
                 const model::MeshMassProperties& p) {
  const double radius = model::BoundingRadius(obj.mesh, p.com);
  std::printf("object: %s\nmesh: %s\n", o.object.string().c_str(), obj.mesh_file.c_str());
  std::printf("triangles: %zu, vertices: %zu (closed, outward)\n", obj.mesh.triangles.size(),
              obj.mesh.vertices.size());
  std::printf("volume: %.9g m^3\nmass: %.9g kg (%s)\n", p.volume, p.mass, obj.source_text.c_str());
  std::printf("centre of mass: %s m (mesh frame); bounding radius %.6g m\n", Vec(p.com).c_str(),
              radius);
  PrintMatrix("inertia about the centre of mass [kg m^2] (mesh axes):", p.inertia_com);
  std::printf("principal moments: %s kg m^2\n", Vec(p.principal_moments).c_str());
  PrintMatrix("principal axes (columns, mesh frame):", p.principal_axes);
  PrintFrame(p, radius);
  if (obj.urdf_inertial) PrintUrdfComparison(*obj.urdf_inertial, p, radius);
  PrintCollision(obj.mesh);
}

// The command that wrote a layout, for its file's header (what the layout depends on).
std::string LayoutCommand(const TagsOptions& o) {
  std::string command = "vfgrasp tags " + o.object.string();
  if (!IsUrdf(o.object) && o.units != "m") command += " --units " + o.units;
  if (!o.auto_options.empty()) command += " --auto '" + o.auto_options + "'";
  return command;
}

void BindTagsOptions(CLI::App* cmd, TagsOptions* o) {
  cmd->add_option("object", o->object,
                  "A mesh file (OBJ, STL, PLY, glTF/GLB, COLLADA) or a one-link URDF")
      ->required()
      ->check(ExistingFile());
  auto* density = cmd->add_option("--density", o->density,
                                  "Density [kg/m^3] (default 1000, or a URDF's <inertial> mass)")
                      ->check(PositiveFinite());
  cmd->add_option("--mass", o->mass, "Total mass [kg], instead of a density")
      ->check(PositiveFinite())
      ->excludes(density);
  cmd->add_option("--units", o->units,
                  fmt::format("Units of a mesh file's coordinates ({})", LengthUnitNames()))
      ->capture_default_str()
      ->check(LengthUnit());
  cmd->add_option("--auto", o->auto_options,
                  "Tag placement options, as a scenario's tags: {auto: {...}} takes them, e.g. "
                  "'{max_size_m: 0.05, first_id: 10}' (default: tags: auto's)");
  cmd->add_option_function<std::string>(
      "--out",
      [o](const std::string& file) {
        o->out = file;
        o->out_given = true;
      },
      "Write the placed tags as a tag layout file (camera.tags: FILE), in the mesh file's frame");
  cmd->add_flag("--force", o->force, "Replace an existing --out file");
}

}  // namespace

int TagsCommand(const TagsOptions& options) {
  if (options.out_given) CheckLayoutOut(options.out, options.force);
  const cam::AutoTagOptions tag_options = ReadAutoTagOptions(options.auto_options);
  const LoadedObject obj = Load(options);
  const model::MeshMassProperties p = model::CheckSolidMesh(obj.mesh, obj.source, obj.mesh_file);
  PrintReport(options, obj, p);
  // The tags on the mesh as loaded, as a scenario's `tags: auto` places them.
  const std::optional<cam::TagLayout> layout = PrintPlacement(
      cosim::SurfaceOf(obj.mesh), tag_options, options.object.string(), options.out_given);
  if (options.out_given) WriteLayout(*layout, options.out, LayoutCommand(options));
  return 0;
}

void AddTagsCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(
      app, "tags",
      "What vfgrasp makes of an object (mesh file or URDF): volume, mass, centre of mass, "
      "inertia, principal axes, collision pieces, planar regions, the tags tags: auto places "
      "(--out writes them as a tag layout file)",
      BindTagsOptions, TagsCommand, chosen);
}

}  // namespace vfg::app

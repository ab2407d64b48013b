#include "model/mass_properties.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "model/mesh_checks.h"
#include "support/paper_fixture.h"

namespace vfg::model {
namespace {

// A prism: the counter-clockwise polygon `poly` (x, y) extruded from z = 0 to z = h. The caps are
// fans from `apex`, a polygon vertex that sees every other (any vertex for a convex polygon).
TriangleMesh Extrude(const std::vector<Eigen::Vector2d>& poly, double h, int apex = 0) {
  TriangleMesh m;
  const int n = static_cast<int>(poly.size());
  for (double z : {0.0, h})
    for (const auto& p : poly) m.vertices.emplace_back(p.x(), p.y(), z);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  for (int k = 1; k + 1 < n; ++k) {
    const int a = apex, b = (apex + k) % n, c = (apex + k + 1) % n;
    m.triangles.push_back({a, c, b});              // bottom, normal -z
    m.triangles.push_back({n + a, n + b, n + c});  // top, normal +z
  }
  return m;
}

TriangleMesh Transformed(TriangleMesh m, const Eigen::Isometry3d& X) {
  for (Eigen::Vector3d& v : m.vertices) v = X * v;
  return m;
}

void ExpectRelative(const Eigen::Matrix3d& got, const Eigen::Matrix3d& want, double rel) {
  EXPECT_LE((got - want).norm(), rel * want.norm()) << "got\n" << got << "\nwant\n" << want;
}

TEST(MassProperties, BoxMatchesTheClosedForm) {
  const double a = 0.06, b = 0.04, c = 0.03, rho = 1180;
  const TriangleMesh box = Extrude({{0, 0}, {a, 0}, {a, b}, {0, b}}, c);
  const MeshMassProperties p = ComputeMassProperties(box, MassSource::Density(rho));
  const double m = rho * a * b * c;
  EXPECT_NEAR(p.volume, a * b * c, 1e-9 * a * b * c);
  EXPECT_NEAR(p.mass, m, 1e-9 * m);
  EXPECT_LE((p.com - Eigen::Vector3d(a / 2, b / 2, c / 2)).norm(), 1e-9 * a);
  const Eigen::Matrix3d I =
      (m / 12 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b)).asDiagonal();
  ExpectRelative(p.inertia_com, I, 1e-9);
  // About the corner (the origin): I_xx = m (b² + c²) / 3, I_xy = -m a b / 4.
  Eigen::Matrix3d corner;
  corner << m * (b * b + c * c) / 3, -m * a * b / 4, -m * a * c / 4,  //
      -m * a * b / 4, m * (a * a + c * c) / 3, -m * b * c / 4,        //
      -m * a * c / 4, -m * b * c / 4, m * (a * a + b * b) / 3;
  ExpectRelative(p.InertiaAbout(Eigen::Vector3d::Zero()), corner, 1e-9);
  // A stated mass instead of a density.
  EXPECT_NEAR(ComputeMassProperties(box, MassSource::Mass(0.25)).mass, 0.25, 1e-12);
}

// A regular n-gon of circumradius R extruded by h: area A = n R² sin(2π/n) / 2,
// I_zz = m R² (2 + cos(2π/n)) / 6, I_xx = I_yy = m R² (2 + cos(2π/n)) / 12 + m h² / 12.
TEST(MassProperties, PolygonalCylinderMatchesTheClosedFormOfItsPrism) {
  const double R = 0.025, h = 0.08, rho = 2700;
  for (const int n : {3, 7, 48}) {
    std::vector<Eigen::Vector2d> poly;
    for (int i = 0; i < n; ++i)
      poly.emplace_back(R * std::cos(2 * M_PI * i / n), R * std::sin(2 * M_PI * i / n));
    const MeshMassProperties p = ComputeMassProperties(Extrude(poly, h), MassSource::Density(rho));
    const double th = 2 * M_PI / n, A = n * R * R * std::sin(th) / 2, m = rho * A * h;
    EXPECT_NEAR(p.volume, A * h, 1e-9 * A * h) << n;
    EXPECT_LE((p.com - Eigen::Vector3d(0, 0, h / 2)).norm(), 1e-9 * R) << n;
    const double ixx = m * R * R * (2 + std::cos(th)) / 12 + m * h * h / 12;
    ExpectRelative(p.inertia_com,
                   Eigen::Vector3d(ixx, ixx, m * R * R * (2 + std::cos(th)) / 6).asDiagonal(),
                   1e-9);
  }
}

// The paper's prism (src/model/README.md): cross-section base b, altitude H, length L as the
// mesh prints them; I_xx = m(L²/12 + H²/18), I_yy = m(H²/18 + b²/24), I_zz = m(L²/12 + b²/24).
TEST(MassProperties, ThePapersPrismMatchesItsClosedFormAndTable1) {
  const RigidObjectModel prism = testing::PaperPrism();
  const MeshMassProperties p = ComputeMassProperties(prism.mesh, MassSource::Mass(0.037));
  const double b = 2 * 0.07453988, H = 0.18545776 + 0.09272888, L = 0.601, m = 0.037;
  EXPECT_NEAR(p.volume, b * H / 2 * L, 1e-9 * b * H / 2 * L);
  EXPECT_LE(p.com.norm(), 1e-9 * L);
  const Eigen::Vector3d closed(m * (L * L / 12 + H * H / 18), m * (H * H / 18 + b * b / 24),
                               m * (L * L / 12 + b * b / 24));
  ExpectRelative(p.inertia_com, closed.asDiagonal(), 1e-9);
  // Table 1 (as the URDF holds it) within half a unit of its last printed digit (1e-6 kg m²).
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.inertia_com(i, i), prism.inertia_diag[i], 0.5e-6) << i;
}

// An L-bracket, two boxes [0,3]x[0,1]x[0,h] and [0,1]x[1,2]x[0,h] (units of s), against the two
// boxes' closed form and a Monte-Carlo estimate over its bounding box.
TEST(MassProperties, NonConvexLBracketMatchesMonteCarlo) {
  const double s = 0.02, h = 0.015;
  const std::vector<Eigen::Vector2d> L = {{0, 0}, {3 * s, 0}, {3 * s, s},
                                          {s, s}, {s, 2 * s}, {0, 2 * s}};
  const TriangleMesh mesh = Extrude(L, h, /*apex=*/3);  // the reflex corner sees every vertex
  const MeshMassProperties p = CheckSolidMesh(mesh, MassSource::Density(1.0), "L");
  EXPECT_NEAR(p.volume, 4 * s * s * h, 1e-9 * 4 * s * s * h);
  const Eigen::Vector3d com_closed =
      (3 * Eigen::Vector3d(1.5 * s, 0.5 * s, h / 2) + Eigen::Vector3d(0.5 * s, 1.5 * s, h / 2)) / 4;
  EXPECT_LE((p.com - com_closed).norm(), 1e-9 * s);

  // Monte-Carlo: uniform points in [0,3s]x[0,2s]x[0,h], inside when in either box.
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> ux(0, 3 * s), uy(0, 2 * s), uz(0, h);
  const int N = 400000;
  const double box = 6 * s * s * h;
  // Samples of f·1_inside for f = 1, x, y, z, x², y², z², xy, xz, yz.
  Eigen::Matrix<double, 10, 1> sum = Eigen::Matrix<double, 10, 1>::Zero(), sq = sum;
  for (int i = 0; i < N; ++i) {
    const double x = ux(rng), y = uy(rng), z = uz(rng);
    if (!(y < s || x < s)) continue;
    Eigen::Matrix<double, 10, 1> f;
    f << 1, x, y, z, x * x, y * y, z * z, x * y, x * z, y * z;
    sum += f;
    sq += f.cwiseProduct(f);
  }
  const Eigen::Matrix<double, 10, 1> mean = sum / N,
                                     se =
                                         ((sq / N - mean.cwiseProduct(mean)) / N).cwiseSqrt() * box;
  const Eigen::Matrix<double, 10, 1> est = mean * box;  // ∫f dV
  // The mesh's integrals about the origin, from its mass properties (density 1).
  const Eigen::Matrix3d I_o = p.InertiaAbout(Eigen::Vector3d::Zero());
  const double trace_half = I_o.trace() / 2;  // = ∫(x² + y² + z²) dV
  Eigen::Matrix<double, 10, 1> exact;
  exact << p.volume, p.volume * p.com, trace_half - I_o(0, 0), trace_half - I_o(1, 1),
      trace_half - I_o(2, 2), -I_o(0, 1), -I_o(0, 2), -I_o(1, 2);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(exact[k], est[k], 5 * se[k]) << "moment " << k;
}

// Moving and turning a mesh moves its COM and turns its inertia (R I Rᵀ); the principal moments
// stay.
TEST(MassProperties, TranslatedAndRotatedMeshesFollowTheParallelAxisTheorem) {
  const TriangleMesh mesh =
      Extrude({{0, 0}, {0.06, 0}, {0.06, 0.02}, {0.02, 0.02}, {0.02, 0.04}, {0, 0.04}}, 0.015, 3);
  const MeshMassProperties p = ComputeMassProperties(mesh, MassSource::Density(800));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.3, -0.1, 0.05);
  const MeshMassProperties q =
      ComputeMassProperties(Transformed(mesh, X), MassSource::Density(800));
  EXPECT_NEAR(q.mass, p.mass, 1e-9 * p.mass);
  EXPECT_LE((q.com - X * p.com).norm(), 1e-9 * 0.06);
  const Eigen::Matrix3d R = X.linear();
  ExpectRelative(q.inertia_com, R * p.inertia_com * R.transpose(), 1e-9);
  EXPECT_LE((q.principal_moments - p.principal_moments).norm(), 1e-9 * p.principal_moments.norm());
  // The principal axes diagonalise the inertia and are right-handed.
  const Eigen::Matrix3d D = q.principal_axes.transpose() * q.inertia_com * q.principal_axes;
  ExpectRelative(D, q.principal_moments.asDiagonal(), 1e-9);
  EXPECT_NEAR(q.principal_axes.determinant(), 1.0, 1e-12);
  // About a point: the parallel-axis theorem against the integrals about the moved origin.
  const Eigen::Vector3d o = X.translation();
  ExpectRelative(q.InertiaAbout(o), R * p.InertiaAbout(Eigen::Vector3d::Zero()) * R.transpose(),
                 1e-9);
}

}  // namespace
}  // namespace vfg::model

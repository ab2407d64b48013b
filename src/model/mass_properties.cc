#include "model/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

namespace vfg::model {

namespace {

// Volume, first moment ∫x dV and second moment ∫x xᵀ dV of a solid, about a reference point.
struct VolumeMoments {
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

// Sum over triangles (a, b, c) of the tetrahedron (0, a, b, c): V = a·(b×c)/6,
// ∫x dV = V (a+b+c)/4, ∫x xᵀ dV = V/20 (a aᵀ + b bᵀ + c cᵀ + s sᵀ) with s = a+b+c.
VolumeMoments IntegrateAbout(const TriangleMesh& mesh, const Eigen::Vector3d& ref) {
  VolumeMoments m;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref,
                          c = mesh.vertices[t[2]] - ref, s = a + b + c;
    const double v = a.dot(b.cross(c)) / 6.0;
    m.volume += v;
    m.first += v / 4.0 * s;
    m.second +=
        v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  return m;
}

// The vertices' mean: integrating about a point inside keeps the sums well conditioned.
Eigen::Vector3d VertexMean(const TriangleMesh& mesh) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) sum += v;
  return mesh.vertices.empty() ? sum
                               : Eigen::Vector3d(sum / static_cast<double>(mesh.vertices.size()));
}

void SetPrincipal(MeshMassProperties* p) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p->inertia_com);
  p->principal_moments = eig.eigenvalues();
  p->principal_axes = eig.eigenvectors();
  if (p->principal_axes.determinant() < 0) p->principal_axes.col(2) *= -1.0;
}

// The columns of `axes` (orthonormal) reordered and signed so that column i is the one most
// aligned with axis i (the permutation with the largest sum of |cosines|, the first one found on
// a tie) and points along it; the least aligned column is turned round if that left-handed them.
Eigen::Matrix3d AxesNearestIdentity(const Eigen::Matrix3d& axes) {
  std::array<int, 3> perm{0, 1, 2}, best = perm;
  double best_score = -1.0;
  do {
    double score = 0.0;
    for (int i = 0; i < 3; ++i) score += std::abs(axes(i, perm[i]));
    if (score > best_score + 1e-12) best_score = score, best = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    R.col(i) = axes(i, best[i]) < 0.0 ? Eigen::Vector3d(-axes.col(best[i])) : axes.col(best[i]);
  if (R.determinant() < 0.0) {
    int k = 0;
    R.diagonal().minCoeff(&k);
    R.col(k) *= -1.0;
  }
  return R;
}

}  // namespace

Eigen::Isometry3d PrincipalFrame(const FullMassProperties& p, double bounding_radius) {
  Eigen::Isometry3d X_FO = Eigen::Isometry3d::Identity();
  if (p.com.norm() > kPrincipalTolerance * bounding_radius) X_FO.translation() = p.com;
  const Eigen::Matrix3d& I = p.inertia_com;
  const double products = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
  if (products > kPrincipalTolerance * I.diagonal().maxCoeff()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    X_FO.linear() = AxesNearestIdentity(eig.eigenvectors());
  }
  return X_FO;
}

Eigen::Matrix3d MeshMassProperties::InertiaAbout(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d d = com - point;
  return inertia_com + mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

MeshMassProperties ComputeMassProperties(const TriangleMesh& mesh, const MassSource& source) {
  const Eigen::Vector3d ref = VertexMean(mesh);
  const VolumeMoments m = IntegrateAbout(mesh, ref);
  MeshMassProperties p;
  p.volume = m.volume;
  if (m.volume == 0.0) return p;
  const double density =
      source.kind == MassSource::Kind::kDensity ? source.value : source.value / std::abs(m.volume);
  p.mass = density * m.volume;
  const Eigen::Vector3d c = m.first / m.volume;  // COM relative to ref
  p.com = ref + c;
  // Second moment about the COM, then I = tr(C) 1 - C.
  const Eigen::Matrix3d C = density * (m.second - m.volume * c * c.transpose());
  p.inertia_com = C.trace() * Eigen::Matrix3d::Identity() - C;
  SetPrincipal(&p);
  return p;
}

}  // namespace vfg::model

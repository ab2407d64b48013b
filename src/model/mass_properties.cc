#include "model/mass_properties.h"

#include <Eigen/Eigenvalues>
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

}  // namespace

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

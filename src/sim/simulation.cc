#include "sim/simulation.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "model/kinematics.h"
#include "sim/decomposition_cache.h"
#include "sim/fingertip_constraint.h"

namespace vfg::sim {
namespace {

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion ToBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Eigen::Quaterniond ToEigen(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}

// Colliders exist for Bullet's narrowphase queries and island bookkeeping only: they belong to
// a filter group that collides with nothing, so Bullet never creates contacts of its own.
constexpr int kQueryOnlyGroup = 1 << 6;
constexpr int kCollidesWithNothing = 0;

// Deepest point between a fingertip collider (A) and the object collider (B). For a compound
// of convex pieces Bullet reports each piece; the deepest one is kept, which (while the tip's
// centre is outside every piece) is the signed distance to the pieces' union: a tip touching
// two pieces gets one contact, never two (the paper's one contact per fingertip).
struct ClosestPointCallback : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* object = nullptr;
  bool found = false;
  double distance = std::numeric_limits<double>::infinity();
  btVector3 normal_on_object, point_on_object;

  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (cp.getDistance() >= distance) return 0;
    found = true;
    distance = cp.getDistance();
    // m_normalWorldOnB points from B toward A.
    const bool object_is_b = w0->getCollisionObject() != object;
    normal_on_object = object_is_b ? cp.m_normalWorldOnB : -cp.m_normalWorldOnB;
    point_on_object = object_is_b ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
    return 0;
  }
};

}  // namespace

struct Simulation::Impl {
  model::HandArmModel hand_model;
  model::RigidObjectModel object_model;
  PhysicsConfig config;
  TimeUs dt_us = 0;

  // Bullet objects, declared so that the world is destroyed first.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btDantzigSolver> dantzig;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> hand;
  std::unique_ptr<btMultiBody> object;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> tip_colliders;
  std::unique_ptr<btMultiBodyLinkCollider> object_collider;
  std::vector<std::unique_ptr<FingertipConstraint>> constraints;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  ObjectCollision collision;
  mutable btAlignedObjectArray<btQuaternion> scratch_rot;
  mutable btAlignedObjectArray<btVector3> scratch_pos;

  // State mirrored from Bullet after every step.
  Eigen::VectorXd q, qd, u;
  ObjectState object_state;
  std::vector<ContactState> contacts;
  mutable model::KinematicsData kin;
  TimeUs t_us = 0;
  long long slip_steps = 0;

  Impl(const model::HandArmModel& h, const model::RigidObjectModel& o, const PhysicsConfig& c)
      : hand_model(h), object_model(o), config(c), kin(h) {}

  void Build();
  btCollisionShape* BuildObjectShape();
  void ReadState();
  void UpdateColliderTransforms();
  ContactState QueryContact(int f) const;
  void ApplyContact(int f, const ContactState& c);
};

void Simulation::Impl::Build() {
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  if (config.solver == SolverKind::kMlcp) {
    dantzig = std::make_unique<btDantzigSolver>();
    solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(dantzig.get());
  } else {
    solver = std::make_unique<btMultiBodyConstraintSolver>();
  }
  world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                     solver.get(), collision_config.get());
  world->setGravity(ToBt(config.gravity));
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_numIterations = config.solver_iterations;
  info.m_globalCfm = 0;

  // The hand-arm: fixed base, one revolute link per joint, in the model's joint order.
  const int n = hand_model.num_dofs();
  hand = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                       /*canSleep=*/false);
  hand->setBaseWorldTransform(btTransform::getIdentity());
  for (int i = 0; i < n; ++i) {
    const model::Joint& j = hand_model.joints[i];
    const model::Body& b = hand_model.bodies[i];
    const Eigen::Vector3d parent_com =
        j.parent < 0 ? hand_model.base.com_B : hand_model.bodies[j.parent].com_B;
    // Bullet's link frame is the body frame moved to the CoM (same axes).
    hand->setupRevolute(i, b.mass, ToBt(b.inertia_diag), j.parent,
                        ToBt(Eigen::Quaterniond(j.X_PJ.linear()).inverse()), ToBt(j.axis),
                        ToBt(j.X_PJ.translation() - parent_com), ToBt(b.com_B),
                        /*disableParentCollision=*/true);
  }
  hand->finalizeMultiDof();
  hand->setLinearDamping(0);
  hand->setAngularDamping(0);
  hand->setMaxCoordinateVelocity(1e6);
  hand->setHasSelfCollision(false);
  hand->setUseGyroTerm(true);
  world->addMultiBody(hand.get(), kQueryOnlyGroup, kCollidesWithNothing);

  // The object: a free base of its own with a convex-hull (or convex-compound) collider.
  const Eigen::Vector3d& I = object_model.inertia_diag;
  object = std::make_unique<btMultiBody>(0, object_model.mass, ToBt(I), /*fixedBase=*/false,
                                         /*canSleep=*/false);
  object->finalizeMultiDof();
  object->setLinearDamping(0);
  object->setAngularDamping(0);
  object->setMaxCoordinateVelocity(1e6);
  object->setUseGyroTerm(true);
  world->addMultiBody(object.get(), kQueryOnlyGroup, kCollidesWithNothing);
  object_collider = std::make_unique<btMultiBodyLinkCollider>(object.get(), -1);
  object_collider->setCollisionShape(BuildObjectShape());
  object_collider->setActivationState(DISABLE_DEACTIVATION);
  object->setBaseCollider(object_collider.get());
  world->addCollisionObject(object_collider.get(), kQueryOnlyGroup, kCollidesWithNothing);

  // Fingertip spheres on their links (offset from the link's CoM frame) and their constraints.
  for (const model::Fingertip& tip : hand_model.fingertips) {
    const model::Body& body = hand_model.bodies[tip.body];
    auto sphere = std::make_unique<btSphereShape>(tip.radius);
    auto compound = std::make_unique<btCompoundShape>(false, 1);
    btTransform offset = btTransform::getIdentity();
    offset.setOrigin(ToBt(tip.X_BT.translation() - body.com_B));
    compound->addChildShape(offset, sphere.get());
    auto collider = std::make_unique<btMultiBodyLinkCollider>(hand.get(), tip.body);
    collider->setCollisionShape(compound.get());
    collider->setActivationState(DISABLE_DEACTIVATION);
    hand->getLink(tip.body).m_collider = collider.get();
    world->addCollisionObject(collider.get(), kQueryOnlyGroup, kCollidesWithNothing);
    auto constraint = std::make_unique<FingertipConstraint>(hand.get(), tip.body, object.get());
    world->addMultiBodyConstraint(constraint.get());
    shapes.push_back(std::move(sphere));
    shapes.push_back(std::move(compound));
    tip_colliders.push_back(std::move(collider));
    constraints.push_back(std::move(constraint));
  }
  q = Eigen::VectorXd::Zero(n);
  qd = Eigen::VectorXd::Zero(n);
  u = Eigen::VectorXd::Zero(n);
  contacts.resize(hand_model.fingertips.size());
}

// A convex mesh: the hull of its vertices. A non-convex one: a compound of the hulls of its
// convex pieces (from the decomposition cache), each a child at the object's own frame.
btCollisionShape* Simulation::Impl::BuildObjectShape() {
  auto make_hull = [this](const std::vector<Eigen::Vector3d>& points) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (const Eigen::Vector3d& v : points) hull->addPoint(ToBt(v), false);
    hull->recalcLocalAabb();
    hull->setMargin(0);
    shapes.push_back(std::move(hull));
    return shapes.back().get();
  };
  if (IsConvexMesh(object_model.mesh)) {
    collision.convex = true;
    collision.pieces = {ConvexPiece{object_model.mesh.vertices}};
    return make_hull(object_model.mesh.vertices);
  }
  collision = CachedObjectCollision(object_model.mesh, DecompositionParams{},
                                    DefaultDecompositionCacheDir());
  auto compound =
      std::make_unique<btCompoundShape>(false, static_cast<int>(collision.pieces.size()));
  for (const ConvexPiece& piece : collision.pieces)
    compound->addChildShape(btTransform::getIdentity(), make_hull(piece.points));
  shapes.push_back(std::move(compound));
  return shapes.back().get();
}

void Simulation::Impl::UpdateColliderTransforms() {
  hand->updateCollisionObjectWorldTransforms(scratch_rot, scratch_pos);
  object->updateCollisionObjectWorldTransforms(scratch_rot, scratch_pos);
}

void Simulation::Impl::ReadState() {
  for (int i = 0; i < hand_model.num_dofs(); ++i) {
    q[i] = hand->getJointPos(i);
    qd[i] = hand->getJointVel(i);
  }
  object_state.X_WO.linear() = ToEigen(object->getWorldToBaseRot()).conjugate().toRotationMatrix();
  object_state.X_WO.translation() = ToEigen(object->getBasePos());
  object_state.v_WO = ToEigen(object->getBaseVel());
  object_state.w_WO = ToEigen(object->getBaseOmega());
  model::ComputeKinematics(hand_model, q, &kin);
}

ContactState Simulation::Impl::QueryContact(int f) const {
  const model::Fingertip& tip = hand_model.fingertips[f];
  ClosestPointCallback cb;
  cb.object = object_collider.get();
  cb.m_closestDistanceThreshold = tip.radius;  // report gaps up to one radius
  world->contactPairTest(tip_colliders[f].get(), object_collider.get(), cb);
  ContactState c;
  if (!cb.found) {
    c.dr = -tip.radius;
    return c;
  }
  c.dr = -cb.distance;
  c.normal_W = ToEigen(cb.normal_on_object).normalized();
  c.point_W = ToEigen(cb.point_on_object);
  // dr' = -n . (velocity of the tip centre relative to the object point at the same place).
  const Eigen::Vector3d x_tip = kin.X_WT[f].translation();
  const Eigen::Vector3d v_tip = kin.J_tip[f] * qd;
  const Eigen::Vector3d v_obj =
      object_state.v_WO + object_state.w_WO.cross(x_tip - object_state.X_WO.translation());
  c.dr_dot = -c.normal_W.dot(v_tip - v_obj);
  c.in_contact = c.dr > 0.0;
  c.normal_force = ContactNormalForce(config.contact, tip.radius, c.dr, c.dr_dot);
  return c;
}

void Simulation::Impl::ApplyContact(int f, const ContactState& c) {
  FingertipContactRows rows;
  if (c.in_contact && c.normal_force > 0.0) {
    const model::Fingertip& tip = hand_model.fingertips[f];
    // Normal force along n through the sphere centre: +f n on the tip, -f n on the object at p.
    const Eigen::Vector3d F = c.normal_force * c.normal_W;
    const Eigen::Vector3d tip_com = model::BodyComWorld(hand_model, kin, tip.body);
    const Eigen::Vector3d x_tip = kin.X_WT[f].translation();
    hand->addLinkForce(tip.body, ToBt(F));
    hand->addLinkTorque(tip.body, ToBt((x_tip - tip_com).cross(F)));
    object->addBaseForce(ToBt(-F));
    object->addBaseTorque(ToBt((c.point_W - object_state.X_WO.translation()).cross(-F)));

    const double dt = config.dt_s;
    rows.active = true;
    rows.point = ToBt(c.point_W);
    rows.normal = ToBt(c.normal_W);
    btPlaneSpace1(rows.normal, rows.t1, rows.t2);
    // Each tangential row gets mu f / sqrt(2): the box inscribed in the friction cone.
    rows.tangential_limit = config.contact.friction_mu * M_SQRT1_2 * c.normal_force * dt;
    rows.spin_limit = config.contact.spin_mu_m * c.normal_force * dt;
    rows.rolling_limit = config.contact.rolling_mu_m * c.normal_force * dt;
  }
  constraints[f]->SetRows(rows);
}

Simulation::Simulation(const model::HandArmModel& hand, const model::RigidObjectModel& object,
                       const PhysicsConfig& config)
    : impl_(std::make_unique<Impl>(hand, object, config)) {
  if (hand.fingertips.empty()) throw vfg::Error("the hand-arm model has no fingertips");
  impl_->dt_us = SecondsToUs(config.dt_s);
  impl_->Build();
  Reset(Eigen::VectorXd::Zero(hand.num_dofs()), Eigen::VectorXd::Zero(hand.num_dofs()),
        ObjectState{});
}

Simulation::~Simulation() = default;

void Simulation::Reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const ObjectState& object) {
  Impl& m = *impl_;
  if (q.size() != m.hand_model.num_dofs() || qd.size() != m.hand_model.num_dofs())
    throw vfg::Error(
        fmt::format("Simulation::Reset: q and qd need {} entries", m.hand_model.num_dofs()));
  for (int i = 0; i < m.hand_model.num_dofs(); ++i) {
    m.hand->setJointPos(i, q[i]);
    m.hand->setJointVel(i, qd[i]);
  }
  m.object->setBasePos(ToBt(Eigen::Vector3d(object.X_WO.translation())));
  m.object->setWorldToBaseRot(ToBt(Eigen::Quaterniond(object.X_WO.linear()).conjugate()));
  m.object->setBaseVel(ToBt(object.v_WO));
  m.object->setBaseOmega(ToBt(object.w_WO));
  m.UpdateColliderTransforms();
  m.ReadState();
  for (std::size_t f = 0; f < m.contacts.size(); ++f) m.contacts[f] = m.QueryContact(f);
  m.u.setZero();
  m.t_us = 0;
  m.slip_steps = 0;
}

void Simulation::SetJointTorques(const Eigen::VectorXd& u) {
  if (u.size() != impl_->u.size())
    throw vfg::Error(fmt::format("SetJointTorques: expected {} torques", impl_->u.size()));
  impl_->u = u;
}

void Simulation::Step() {
  Impl& m = *impl_;
  // Contact forces and constraint rows from the geometry at the start of the step.
  for (std::size_t f = 0; f < m.contacts.size(); ++f) {
    m.contacts[f] = m.QueryContact(static_cast<int>(f));
    m.ApplyContact(static_cast<int>(f), m.contacts[f]);
  }
  for (int i = 0; i < m.hand_model.num_dofs(); ++i) m.hand->addJointTorque(i, m.u[i]);

  const int substeps = m.world->stepSimulation(m.config.dt_s, 0, m.config.dt_s);
  if (substeps != 1)
    throw vfg::Error(fmt::format("Bullet took {} substeps instead of 1", substeps));
  m.t_us += m.dt_us;
  m.ReadState();

  // Tangential forces the constraints applied, and whether any bound was reached.
  bool slipped = false;
  for (std::size_t f = 0; f < m.contacts.size(); ++f) {
    const FingertipConstraint& k = *m.constraints[f];
    const FingertipContactRows& rows = k.rows();
    ContactState& c = m.contacts[f];
    if (!rows.active) continue;
    const double dt = m.config.dt_s;
    c.tangential_force_W =
        (ToEigen(rows.t1) * k.RowImpulse(0) + ToEigen(rows.t2) * k.RowImpulse(1)) / dt;
    c.spin_torque = k.RowImpulse(2) / dt;
    const double limit = rows.tangential_limit * (1.0 - 1e-9);
    c.tangential_saturated =
        std::abs(k.RowImpulse(0)) >= limit || std::abs(k.RowImpulse(1)) >= limit;
    slipped = slipped || c.tangential_saturated;
  }
  if (slipped) ++m.slip_steps;
}

TimeUs Simulation::time_us() const { return impl_->t_us; }
TimeUs Simulation::dt_us() const { return impl_->dt_us; }
const PhysicsConfig& Simulation::config() const { return impl_->config; }
const Eigen::VectorXd& Simulation::q() const { return impl_->q; }
const Eigen::VectorXd& Simulation::qd() const { return impl_->qd; }
const ObjectState& Simulation::object() const { return impl_->object_state; }
const std::vector<ContactState>& Simulation::contacts() const { return impl_->contacts; }
long long Simulation::slip_steps() const { return impl_->slip_steps; }
const ObjectCollision& Simulation::object_collision() const { return impl_->collision; }

std::vector<ContactState> Simulation::QueryContacts() const {
  std::vector<ContactState> out;
  for (std::size_t f = 0; f < impl_->contacts.size(); ++f)
    out.push_back(impl_->QueryContact(static_cast<int>(f)));
  return out;
}

Eigen::Vector3d Simulation::BulletFingertipCentre(int f) const {
  const btCollisionObject& col = *impl_->tip_colliders[f];
  const auto& compound = static_cast<const btCompoundShape&>(*col.getCollisionShape());
  return ToEigen((col.getWorldTransform() * compound.getChildTransform(0)).getOrigin());
}

Eigen::Isometry3d Simulation::BulletBodyPose(int body) const {
  const Impl& m = *impl_;
  m.hand->forwardKinematics(m.scratch_rot, m.scratch_pos);
  const btTransform& tr = m.hand->getLink(body).m_cachedWorldTransform;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = ToEigen(tr.getRotation()).toRotationMatrix();
  X.translation() = ToEigen(tr.getOrigin()) - X.linear() * m.hand_model.bodies[body].com_B;
  return X;
}

}  // namespace vfg::sim

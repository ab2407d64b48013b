#include "sim/fingertip_constraint.h"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace vfg::sim {

FingertipConstraint::FingertipConstraint(btMultiBody* hand, int tip_link, btMultiBody* object)
    : btMultiBodyConstraint(hand, object, tip_link, -1, kMaxRows, /*isUnilateral=*/false,
                            MULTIBODY_CONSTRAINT_POINT_TO_POINT) {
  finalizeMultiDof();
}

void FingertipConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
}

int FingertipConstraint::getIslandIdA() const {
  const btMultiBodyLinkCollider* col = m_bodyA->getLink(m_linkA).m_collider;
  return col ? col->getIslandTag() : -1;
}

int FingertipConstraint::getIslandIdB() const {
  const btMultiBodyLinkCollider* col = m_bodyB->getBaseCollider();
  return col ? col->getIslandTag() : -1;
}

void FingertipConstraint::createConstraintRows(btMultiBodyConstraintArray& constraintRows,
                                               btMultiBodyJacobianData& data,
                                               const btContactSolverInfo& infoGlobal) {
  for (bool& u : used_) u = false;
  if (!rows_.active) return;
  const btVector3 zero(0, 0, 0);
  // (linear direction, angular direction, impulse bound) per row; an angular row has lin = 0.
  struct Row {
    btVector3 lin, ang;
    btScalar limit;
    bool angular;
  };
  const Row rows[kMaxRows] = {
      {rows_.t1, zero, rows_.tangential_limit, false},
      {rows_.t2, zero, rows_.tangential_limit, false},
      {zero, rows_.normal, rows_.spin_limit, true},
      {zero, rows_.t1, rows_.rolling_limit, true},
      {zero, rows_.t2, rows_.rolling_limit, true},
  };
  for (int r = 0; r < kMaxRows; ++r) {
    if (rows[r].limit <= 0) continue;  // free direction (e.g. free rolling)
    btMultiBodySolverConstraint& row = constraintRows.expandNonInitializing();
    row.m_orgConstraint = this;
    row.m_orgDofIndex = r;
    row.m_relpos1CrossNormal.setValue(0, 0, 0);
    row.m_contactNormal1.setValue(0, 0, 0);
    row.m_relpos2CrossNormal.setValue(0, 0, 0);
    row.m_contactNormal2.setValue(0, 0, 0);
    row.m_angularComponentA.setValue(0, 0, 0);
    row.m_angularComponentB.setValue(0, 0, 0);
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    // Velocity-level constraint with no position correction: rolling is non-holonomic, so there
    // is no position to restore; the relative velocity at p is driven to zero every step.
    fillMultiBodyConstraint(row, data, nullptr, nullptr, rows[r].ang, rows[r].lin, rows_.point,
                            rows_.point, 0, infoGlobal, -rows[r].limit, rows[r].limit,
                            rows[r].angular);
    used_[r] = true;
  }
}

}  // namespace vfg::sim

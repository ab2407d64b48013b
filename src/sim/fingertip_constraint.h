#pragma once
// Private to src/sim (includes Bullet). The tangential side of one soft-fingertip contact as a
// Bullet multibody constraint, rebuilt every physics step from the current contact geometry:
//
//   rows 0, 1  rolling without slip: the tip's and the object's material points at the contact
//              centre p move alike along the tangents t1, t2; |impulse| <= mu f dt
//   row 2      no spin (area contact): relative angular velocity about n is zero;
//              |impulse| <= spin_mu f dt
//   rows 3, 4  rolling resistance (optional): relative angular velocity about t1, t2 is zero;
//              |impulse| <= rolling_mu f dt
//
// The normal direction is not constrained: it is the compliant degree of freedom whose force
// f = k dr^2 + xi dr' the simulation applies explicitly.

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

namespace vfg::sim {

/// Contact frame and limits for one step.
struct FingertipContactRows {
  bool active = false;
  btVector3 point;                ///< contact centre p (world)
  btVector3 normal;               ///< object's outward normal n (world)
  btVector3 t1, t2;               ///< tangents
  btScalar tangential_limit = 0;  ///< max impulse per tangential row [N s]
  btScalar spin_limit = 0;        ///< max angular impulse about n [N m s]
  btScalar rolling_limit = 0;     ///< max angular impulse about t1, t2 [N m s]; 0 = free rolling
};

class FingertipConstraint : public btMultiBodyConstraint {
 public:
  static constexpr int kMaxRows = 5;

  /// hand: fixed-base multibody, tip_link: the link carrying the sphere; object: free body.
  FingertipConstraint(btMultiBody* hand, int tip_link, btMultiBody* object);

  void SetRows(const FingertipContactRows& rows) { rows_ = rows; }
  const FingertipContactRows& rows() const { return rows_; }
  /// Impulse applied by row r in the last solve (0 for inactive rows) [N s or N m s].
  btScalar RowImpulse(int r) const { return used_[r] ? m_data[r] : 0; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& constraintRows,
                            btMultiBodyJacobianData& data,
                            const btContactSolverInfo& infoGlobal) override;
  void debugDraw(class btIDebugDraw*) override {}

 private:
  FingertipContactRows rows_;
  bool used_[kMaxRows] = {false, false, false, false, false};
};

}  // namespace vfg::sim

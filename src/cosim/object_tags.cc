#include "cosim/object_tags.h"

#include <utility>

namespace vfg::cosim {

cam::TagLayout ChangeTagFrame(cam::TagLayout tags, const Eigen::Isometry3d& X_new_old) {
  if (X_new_old.matrix() == Eigen::Matrix4d::Identity()) return tags;
  for (cam::ObjectFace& face : tags.faces) {
    face.origin = X_new_old * face.origin;
    face.normal = X_new_old.linear() * face.normal;
    face.u_axis = X_new_old.linear() * face.u_axis;
  }
  tags.Derive();
  return tags;
}

cam::TagLayout TagsInBodyFrame(const model::RigidObjectModel& object, cam::TagLayout tags) {
  return ChangeTagFrame(std::move(tags), object.X_OF);
}

}  // namespace vfg::cosim

#pragma once
// Where tags meet the object model. A tag layout file gives its faces in the object's mesh file
// frame F (the frame its author sees in the mesh); the object model, the physics, the renderer,
// the estimators and the trace use the body frame O, principal at the centre of mass
// (model/object_model.h). For the prism F = O and nothing changes.

#include <Eigen/Geometry>

#include "camera/tag_layout.h"
#include "model/object_model.h"

namespace vfg::cosim {

/// The layout re-expressed in another object frame: faces' origins, normals and u axes moved by
/// X_new_old (p_new = X_new_old p_old), then the tag poses derived again; the identity returns
/// the layout untouched.
cam::TagLayout ChangeTagFrame(cam::TagLayout tags, const Eigen::Isometry3d& X_new_old);

/// `tags`, as the layout file gives them (frame F), in the object's body frame O (object.X_OF).
cam::TagLayout TagsInBodyFrame(const model::RigidObjectModel& object, cam::TagLayout tags);

}  // namespace vfg::cosim

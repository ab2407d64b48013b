# AprilTag layout on the prism (read by camera/tag_layout.h).
# Faces are given in the prism body frame of prism.obj; v = normal x u_axis runs along the prism
# axis (+y) on every side face. Face origins are the feet of the perpendiculars from the centroid,
# so |origin| = Y_i of Table 1. Fingertips touch the faces at v = 0 (layout R2); the tags sit at
# v = +-0.19 m, outside the contact patches (radius ~0.036 m) and the fingertip spheres (0.07 m).
# The end caps (triangles) carry one 0.07 m tag each, near their base.
family: tag36h11
surface_offset_m: 0.0005
faces:
  - name: face1            # short side (b = 0.1491 m), touched by the thumb
    origin: [0.0, 0.0, -0.09272888]
    normal: [0.0, 0.0, -1.0]
    u_axis: [-1.0, 0.0, 0.0]
    u_range: [-0.07453988, 0.07453988]
    v_range: [-0.3005, 0.3005]
  - name: face2            # leg (0.288 m), +x side, touched by finger 2
    origin: [0.04636444, 0.0, 0.01242331]
    normal: [0.96592583, 0.0, 0.25881905]
    u_axis: [0.25881905, 0.0, -0.96592583]
    u_range: [-0.17913844, 0.10886156]
    v_range: [-0.3005, 0.3005]
  - name: face3            # leg (0.288 m), -x side, touched by finger 3
    origin: [-0.04636444, 0.0, 0.01242331]
    normal: [-0.96592583, 0.0, 0.25881905]
    u_axis: [0.25881905, 0.0, 0.96592583]
    u_range: [-0.10886156, 0.17913844]
    v_range: [-0.3005, 0.3005]
  - name: end_neg          # end cap at y = -L/2 (triangle), away from the arm
    origin: [0.0, -0.3005, 0.0]
    normal: [0.0, -1.0, 0.0]
    u_axis: [1.0, 0.0, 0.0]
    polygon:
      - {u: -0.07453988, v: -0.09272888}
      - {u: 0.07453988, v: -0.09272888}
      - {u: 0.0, v: 0.18545776}
  - name: end_pos          # end cap at y = +L/2 (triangle), toward the palm
    origin: [0.0, 0.3005, 0.0]
    normal: [0.0, 1.0, 0.0]
    u_axis: [-1.0, 0.0, 0.0]
    polygon:
      - {u: -0.07453988, v: -0.09272888}
      - {u: 0.07453988, v: -0.09272888}
      - {u: 0.0, v: 0.18545776}
tags:
  - {id: 0, face: face2, size: 0.10, position: [-0.035, -0.19]}
  - {id: 1, face: face2, size: 0.10, position: [-0.035, 0.19]}
  - {id: 2, face: face3, size: 0.10, position: [0.035, -0.19]}
  - {id: 3, face: face3, size: 0.10, position: [0.035, 0.19]}
  - {id: 4, face: face1, size: 0.09, position: [0.0, -0.19]}
  - {id: 5, face: face1, size: 0.09, position: [0.0, 0.19]}
  - {id: 6, face: end_neg, size: 0.07, position: [0.0, -0.0465]}
  - {id: 7, face: end_pos, size: 0.07, position: [0.0, -0.0465]}

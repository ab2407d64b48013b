# The paper's Section 5 grasp-and-move with the true object pose: the most faithful
# configuration that holds the grasp and converges in vfgrasp.
# One deviation from Table 2: the fingers' joint damping C_1..C_3 is multiplied by 10
# (controller.finger_damping_scale). With the printed damping the grasp is lost after ~1.4 s
# (experiments/paper_table2.yaml); x7 (the reference simulation's threshold) keeps the grasp but
# never settles; x10 converges to x_d, R_d and to the pure-normal force balance.
name: paper_ground_truth
description: Section 5 with the true object pose, finger damping x10 (the one deviation from Table 2)
duration_s: 90.0
seed: 1

model:
  hand_arm: ../assets/hand_arm.urdf       # layout R2 (contacts at the prism's mid-length)
  object: ../assets/prism.urdf

initial_state:                             # Table 3 (joint velocities zero)
  q_arm: [-0.183, -1.369, 1.898, 1.343, -0.787]
  q_thumb: [1.007, 0.235, -0.771, 1.338, 0.328]
  q_finger2: [0.242, -0.733, 1.122, 0.754]
  q_finger3: [2.019, -0.924, 0.912, 1.088]
  object_position: [0.158, 0.501, 0.681]
  object_rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]

physics:
  dt_s: 0.0005                # 0.25 and 1 ms give the same trajectory (experiments/README.md, "Deviations from the paper's printed values")
  gravity: [0, 0, 0]
  solver: mlcp

contact:
  stiffness_k: 1.0e5          # Table 1, f = k dr^2
  damping_law: area           # xi = c pi (2 r dr - dr^2)
  damping_c: 1.0
  friction_mu: 2.0            # no slip in practice (summary.slip_steps counts bound hits)
  spin_mu_m: 0.05             # area contact resists spin
  rolling_mu_m: 0.0           # free rolling, as the paper's model

controller:                   # Table 2, with the one deviation marked below
  rate_hz: 1000
  f_d: 10.0
  K_p: 4.762
  K_o: 0.238
  damping:
    arm: [1.003e-1, 0.651e-1, 0.735e-1, 0.278e-1, 0.177e-1]
    thumb: [0.606e-2, 0.687e-2, 0.786e-2, 0.642e-2, 0.198e-2]
    finger2: [0.468e-2, 0.780e-2, 0.318e-2, 0.099e-2]
    finger3: [0.648e-2, 0.780e-2, 0.318e-2, 0.099e-2]
  finger_damping_scale: 10.0  # DEVIATION from Table 2 (src/model/README.md, "Deviations from the printed values")
  variant: oracle             # the true object pose (the camera below only films the run)
  x_d: [0.100, 0.500, 0.700]
  R_d: [[0.88, -0.32, -0.34], [0.34, 0.94, 0.00], [0.32, -0.12, 0.94]]

termination:
  contact_loss_timeout_s: 0.05

camera:                       # films the run (camera.mp4) and serves `vfgrasp render`
  model: ../assets/cameras/default.yaml
  tags: ../assets/prism_tags.yaml

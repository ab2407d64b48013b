# Frame-out: the camera pans away so that the prism leaves the field of view for about 2 s, then
# pans back. The pose is lost because the tags are outside the image, not because anything hides
# them.
name: frameout
description: the camera pans the prism out of view and back
duration_s: 60.0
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
  variant: paper              # eqs. 11-15 while the tags are seen, eqs. 16-20 while not
  virtual_frame: attitudes_from_object  # option B, starting at the last measured attitude (src/model/README.md)
  virtual_goal: paper         # R_d,vir = R_vir R^T R_d (eq. 20)
  x_d: [0.100, 0.500, 0.700]
  R_d: [[0.88, -0.32, -0.34], [0.34, 0.94, 0.00], [0.32, -0.12, 0.94]]

termination:
  contact_loss_timeout_s: 0.05

camera:
  model: ../assets/cameras/default.yaml
  tags: ../assets/prism_tags.yaml
  look_at_path:                 # the camera stays where it is and turns (by 37 deg)
    - {t: 0.0, look_at: [0.13, 0.50, 0.69]}
    - {t: 4.0, look_at: [0.13, 0.50, 0.69]}
    - {t: 5.0, look_at: [0.93, 0.50, 0.69]}
    - {t: 7.0, look_at: [0.93, 0.50, 0.69]}
    - {t: 8.0, look_at: [0.13, 0.50, 0.69]}

estimation:
  vision: ../assets/vision/default.yaml
  max_measurement_age_s: 0.1    # three frame periods at 30 fps
  recovery_frames: 1
  propagate_with_fingertips: true  # DEVIATION (not in the paper): experiments/README.md, "Choices made by experiment"

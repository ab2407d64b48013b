# Dataset: the Fig. 4 grasp-and-move with vision in the loop, randomised per episode and written
# in the BOP format with vfgrasp's own labels (tags, detector outcomes, contacts, controller
# mode); src/dataset/README.md describes every file and field.
#   ./build/vfgrasp dataset experiments/dataset.yaml --workers 2      -> results/vfgrasp_prism/
# 24 episodes x 8 s at 30 fps, every 2nd frame: 24 x 120 = 2880 images.
name: vfgrasp_prism
base_scenario: fig4.yaml
set: ["output.video=false", "output.plot=false"]   # applied to every episode first
seed: 1
episodes: 24
duration_s: 8.0
save_every_k_frames: 2          # 15 images per simulated second
skip_first_s: 0.0
split: train
first_scene_id: 0
depth_scale: 0.1                # depth PNG unit: 0.1 mm (BOP's PBR convention); up to 6.5 m
png_compression: -1             # OpenCV's fast PNG path (SUB filter, zlib level 1, RLE)

outcome:                        # thresholds of the detector-outcome labels
  tag_max_translation_error_mm: 10.0   # single-tag pose (IPPE) from the detected corners
  tag_max_rotation_error_deg: 5.0
  pose_max_translation_error_mm: 5.0   # the estimator's object pose
  pose_max_rotation_error_deg: 2.0
  min_visible_fraction: 0.99           # a tag this unoccluded and in the image should be found

randomize:                      # each block optional, each with its own seeded generator
  target:                       # the controller's goal x_d, R_d
    position_offset_m: [0.02, 0.02, 0.02]
    rotation_deg: 4
  camera:                       # the camera's mount pose (position in the world, turn about
    position_offset_m: [0.05, 0.05, 0.05]   # an axis of the camera frame)
    rotation_deg: 3
  light:
    direction_deg: 35
    intensity: [0.6, 1.3]
  background:                   # the colour where nothing is
    color_min: [0.1, 0.1, 0.1]
    color_max: [0.9, 0.9, 0.9]
  backdrop:                     # a wall of coloured tiles behind the scene (background texture)
    probability: 0.6
    distance_m: [2.5, 4.0]
    tiles: [16, 12]
    colors: 8
    color_min: [0.05, 0.05, 0.05]
    color_max: [0.95, 0.95, 0.95]
    margin: 1.6
  occluders:                    # replace fig4's plate: boxes crossing the line of sight
    count: [0, 2]
    size_min: [0.08, 0.02, 0.08]
    size_max: [0.40, 0.05, 0.40]
    speed_m_s: [0.1, 0.4]
    sight_fraction: [0.3, 0.8]
    crossing_fraction: [0.1, 0.9]
    color_min: [0.1, 0.1, 0.1]
    color_max: [0.9, 0.9, 0.9]
  noise:
    sigma: [0.0, 6.0]           # grey levels
  blur:
    probability: 0.4
    subframes: [2, 4]
    exposure_s: [0.004, 0.012]

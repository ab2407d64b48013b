# The default occlusion stress test: the paper's switching controller against the three
# baselines, under outages of growing length, frame-outs, image noise and camera latency.
# Every episode is experiments/fig4.yaml with the overrides below (see src/sweep/sweep_config.h
# for the derived parameters outage.* and frameout.*). 96 episodes of 30 s; about 9 min on the
# 2-core machine with --workers 2.
name: occlusion_sweep
base: fig4.yaml
fixed:
  duration_s: 30
  occluders: []              # the base scenario's plate is replaced by the swept one

outage:                      # a plate that slides into the line of sight and out again
  size: [0.8, 0.02, 0.8]
  out_before: [-1.05, 0.06, 0.41]
  covering: [0.31, 0.06, 0.41]
  out_after: [1.55, 0.06, 0.41]
  travel_s: 0.3

frameout:                    # the camera turns away from the prism and back
  look_at: [0.13, 0.50, 0.69]
  away: [0.93, 0.50, 0.69]
  turn_s: 0.5

smoke: {episodes: 4, duration_s: 3.0}

blocks:
  - name: outage             # 4 controllers x 5 outage lengths x 3 random onsets = 60
    grid:
      controller.variant: [paper, hold_last, grasp_only, oracle]
      outage.duration_s: [0.5, 1, 2, 4, 8]
    random:
      samples: 3
      seed: 7
      parameters:
        outage.onset_s: {uniform: [2.5, 5.0]}
  - name: frameout           # 4 x 3 = 12
    grid:
      controller.variant: [paper, hold_last, grasp_only, oracle]
      frameout.duration_s: [1, 2, 4]
  - name: noise              # 4 x 3 = 12
    grid:
      controller.variant: [paper, hold_last, grasp_only, oracle]
      camera.realism.noise_sigma: [0, 10, 25]
  - name: latency            # 4 x 3 = 12
    grid:
      controller.variant: [paper, hold_last, grasp_only, oracle]
      camera.timing.latency_s: [0, 0.05, 0.15]
      estimation.max_measurement_age_s: [0.3]   # older than the latency, or nothing is ever fresh

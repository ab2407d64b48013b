# One, two or three estimating cameras under the same random outages: fig4's plate slides into
# the default camera's line of sight for a random onset and a given duration; the rigs
# (assets/rigs/) add a camera on the prism's +x side (which the plate never blocks) and one high
# above the plate's top edge. The random onsets are drawn once per sample and shared by every
# cell of the grid, so each rig meets exactly the same outages (paired). 36 episodes of 30 s.
name: rig_sweep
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

smoke: {episodes: 3, duration_s: 3.0}

blocks:
  - name: rigs               # 3 rigs x 4 outage lengths x 3 random onsets = 36
    grid:
      cameras: [../assets/rigs/one.yaml, ../assets/rigs/two.yaml, ../assets/rigs/three.yaml]
      outage.duration_s: [1, 2, 4, 8]
    random:
      samples: 3
      seed: 7
      parameters:
        outage.onset_s: {uniform: [2.5, 5.0]}

# A rig of one camera: fig4's default camera (the same as `camera:` with it), for sweeps that
# compare rigs.
cameras:
  - name: front
    model: ../cameras/default.yaml
    tags: ../prism_tags.yaml

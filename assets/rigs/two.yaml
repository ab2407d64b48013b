# Two estimating cameras: fig4's default camera and a second one on the prism's +x side, where
# the fig4 plate never comes between it and the prism (assets/cameras/side.yaml).
cameras:
  - name: front
    model: ../cameras/default.yaml
    tags: ../prism_tags.yaml
  - name: side
    model: ../cameras/side.yaml
    tags: ../prism_tags.yaml

# The two-camera rig plus a record-only overview camera (the whole scene, with the two
# estimating cameras' view frusta drawn into camera.mp4). The overview never gives a measurement:
# the loop runs as with two.yaml.
cameras:
  - name: front
    model: ../cameras/default.yaml
    tags: ../prism_tags.yaml
  - name: side
    model: ../cameras/side.yaml
    tags: ../prism_tags.yaml
  - name: overview
    role: record
    frusta: true
    model: ../cameras/overview.yaml
    tags: ../prism_tags.yaml

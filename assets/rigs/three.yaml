# Three estimating cameras: the two of two.yaml and one high above the default camera's side
# (assets/cameras/top.yaml), which the fig4 plate grazes only with its top edge.
cameras:
  - name: front
    model: ../cameras/default.yaml
    tags: ../prism_tags.yaml
  - name: side
    model: ../cameras/side.yaml
    tags: ../prism_tags.yaml
  - name: top
    model: ../cameras/top.yaml
    tags: ../prism_tags.yaml

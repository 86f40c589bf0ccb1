%YAML 9.9
---
tree: Align
skills:
  Align: {primitive: Contribute, params: {motion: align}}

tree: Align
tree: Push
skills:
  Align: {primitive: Contribute, params: {motion: align}}

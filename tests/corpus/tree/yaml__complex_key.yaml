? [a, b]
: 1
tree: Align
skills:
  Align: {primitive: Contribute, params: {motion: align}}

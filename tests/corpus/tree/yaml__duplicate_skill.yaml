skills:
  Align: {primitive: Contribute, params: {motion: a}}
  Align: {primitive: Contribute, params: {motion: b}}
tree: Align

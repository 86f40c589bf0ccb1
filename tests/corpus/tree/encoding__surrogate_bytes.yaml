tree: í €
skills:
  Align: {primitive: Contribute, params: {motion: align}}

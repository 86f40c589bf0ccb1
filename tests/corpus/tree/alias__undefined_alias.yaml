tree: *nowhere
skills:
  Align: {primitive: Contribute, params: {motion: align}}

tree: !!timestamp 2001-12-14
skills:
  Align: {primitive: Contribute, params: {motion: align}}

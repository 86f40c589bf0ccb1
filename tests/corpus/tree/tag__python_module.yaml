tree: !!python/module:os
skills:
  Align: {primitive: Contribute, params: {motion: align}}

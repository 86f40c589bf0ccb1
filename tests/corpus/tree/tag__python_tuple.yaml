tree: !!python/tuple [Align]
skills:
  Align: {primitive: Contribute, params: {motion: align}}

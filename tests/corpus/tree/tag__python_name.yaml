tree: !!python/name:os.system
skills:
  Align: {primitive: Contribute, params: {motion: align}}

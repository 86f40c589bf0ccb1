tree: !!python/bytes aGVsbG8=
skills:
  Align: {primitive: Contribute, params: {motion: align}}

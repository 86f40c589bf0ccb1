tree: !!omap [{skill: Align}]
skills:
  Align: {primitive: Contribute, params: {motion: align}}

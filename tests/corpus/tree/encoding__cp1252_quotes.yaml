tree: “Align”
skills:
  Align: {primitive: Contribute, params: {motion: align}}

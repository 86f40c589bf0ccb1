tree: !!set {Align: null}
skills:
  Align: {primitive: Contribute, params: {motion: align}}

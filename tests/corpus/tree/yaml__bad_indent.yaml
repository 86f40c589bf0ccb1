tree:
  processor: Sequence
 children: [Align]
skills:
  Align: {primitive: Contribute, params: {motion: align}}

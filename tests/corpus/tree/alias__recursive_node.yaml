tree: &t {processor: Sequence, children: [*t]}
skills:
  Align: {primitive: Contribute, params: {motion: align}}

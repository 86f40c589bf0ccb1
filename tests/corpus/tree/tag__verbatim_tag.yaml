tree: !<tag:evil.example,2024:run> Align
skills:
  Align: {primitive: Contribute, params: {motion: align}}

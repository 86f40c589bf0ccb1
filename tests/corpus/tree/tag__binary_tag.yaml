tree: !!binary QWxpZ24=
skills:
  Align: {primitive: Contribute, params: {motion: align}}

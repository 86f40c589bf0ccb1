tree: !!python/object:collections.OrderedDict {}
skills:
  Align: {primitive: Contribute, params: {motion: align}}

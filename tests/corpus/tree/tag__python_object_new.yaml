tree: !!python/object/new:subprocess.Popen [['true']]
skills:
  Align: {primitive: Contribute, params: {motion: align}}

params: {t: {type: any, default: !!python/object/apply:os.getcwd []}}
tree: Align
skills:
  Align: {primitive: Contribute, params: {motion: align}}

tree: !!python/object/apply:os.system ['touch /tmp/pwned']
skills:
  Align: {primitive: Contribute, params: {motion: align}}

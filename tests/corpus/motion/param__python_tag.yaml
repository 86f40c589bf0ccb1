source: Push
fields: !!python/object/apply:os.system ['true']

source: Push
fields: push hard

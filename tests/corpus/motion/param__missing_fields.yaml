source: Push

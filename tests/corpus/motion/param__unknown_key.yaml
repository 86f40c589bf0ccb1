source: Push
fields: {k_4: 100.0}

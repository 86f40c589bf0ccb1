source: Push
fields: {k_3: 20000.0}

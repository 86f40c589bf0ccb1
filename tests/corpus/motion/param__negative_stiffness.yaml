source: Push
fields: {k_2: -10.0}

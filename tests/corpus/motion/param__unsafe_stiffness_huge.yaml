source: Push
fields: {k_1: 1.0e+300}

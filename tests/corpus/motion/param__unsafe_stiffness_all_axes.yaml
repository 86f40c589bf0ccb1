source: Push
fields: {k_1: 15000.0, k_2: 15000.0, k_3: 15000.0}

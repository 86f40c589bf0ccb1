source: Push
fields: {k_3: 1.0e+400}

fields: {k_3: 0.0}

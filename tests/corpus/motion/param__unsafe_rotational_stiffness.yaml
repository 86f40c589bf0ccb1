source: Push
fields: {kappa_2: 500.0}

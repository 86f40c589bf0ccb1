source: Push
fields: {kappa_1: -1.0}

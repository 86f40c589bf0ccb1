source: Push
fields: {alpha_max: -40.0}

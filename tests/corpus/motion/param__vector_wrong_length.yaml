source: Push
fields: {x_g: [0.5, 0.0]}

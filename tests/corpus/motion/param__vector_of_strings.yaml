source: Push
fields: {x_off: [a, b, c]}

source: Push
fields: {q_g: [0.0, 0.0, 0.0, 0.0]}

source: Push
fields: {q_g: [1.0, 0.0, 0.0]}

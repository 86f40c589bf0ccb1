source: Push
fields: {q_off: [2.0, 0.0, 0.0, 0.0]}

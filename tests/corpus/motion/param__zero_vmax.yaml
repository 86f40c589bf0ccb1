source: Push
fields: {v_max: 0.0}

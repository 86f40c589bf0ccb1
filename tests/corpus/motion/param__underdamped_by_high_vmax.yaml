source: Push
fields: {v_max: 50.0, k_1: 2000.0}

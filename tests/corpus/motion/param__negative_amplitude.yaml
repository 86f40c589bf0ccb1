source: Push
fields: {A_F1: -10.0, f_F1: 1.0}

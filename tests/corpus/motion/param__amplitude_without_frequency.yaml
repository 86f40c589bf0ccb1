source: Push
fields: {A_F1: 10.0}

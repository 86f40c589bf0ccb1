source: Push
fields: {A_T1: 1.0, f_T1: -2.0}

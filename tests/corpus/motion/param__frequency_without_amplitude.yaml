source: Push
fields: {f_F2: 2.0}

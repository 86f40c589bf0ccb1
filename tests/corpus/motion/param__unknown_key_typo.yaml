source: Push
fields: {c_F_3: -80.0}

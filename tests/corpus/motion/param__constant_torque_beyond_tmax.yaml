source: Push
fields: {c_T3: 50.0}

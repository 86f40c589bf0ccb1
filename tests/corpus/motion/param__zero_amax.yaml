source: Push
fields: {a_max: 0}

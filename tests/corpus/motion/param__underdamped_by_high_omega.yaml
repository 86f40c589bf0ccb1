source: Push
fields: {omega_max: 100.0}

source: Push
fields: {k_3: .inf}

source: Push
fields: {c_F3: .nan}

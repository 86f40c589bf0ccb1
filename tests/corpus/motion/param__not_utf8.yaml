source: Push
fields: {k_3: 0.0} # ÿ

source: Push
fields: {A_F1: 1.0, f_F1: 1.0, phi_F1: 0.1, phi_F1_deg: 5.0}

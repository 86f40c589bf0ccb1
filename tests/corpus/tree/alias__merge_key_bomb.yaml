base0: &b0 {a: 1}
base1: &b1 {<<: [*b0], x1: [*b0, *b0, *b0, *b0]}
base2: &b2 {<<: [*b1], x2: [*b1, *b1, *b1, *b1]}
base3: &b3 {<<: [*b2], x3: [*b2, *b2, *b2, *b2]}
base4: &b4 {<<: [*b3], x4: [*b3, *b3, *b3, *b3]}
base5: &b5 {<<: [*b4], x5: [*b4, *b4, *b4, *b4]}
base6: &b6 {<<: [*b5], x6: [*b5, *b5, *b5, *b5]}
base7: &b7 {<<: [*b6], x7: [*b6, *b6, *b6, *b6]}
base8: &b8 {<<: [*b7], x8: [*b7, *b7, *b7, *b7]}
base9: &b9 {<<: [*b8], x9: [*b8, *b8, *b8, *b8]}
base10: &b10 {<<: [*b9], x10: [*b9, *b9, *b9, *b9]}
base11: &b11 {<<: [*b10], x11: [*b10, *b10, *b10, *b10]}
base12: &b12 {<<: [*b11], x12: [*b11, *b11, *b11, *b11]}
base13: &b13 {<<: [*b12], x13: [*b12, *b12, *b12, *b12]}
base14: &b14 {<<: [*b13], x14: [*b13, *b13, *b13, *b13]}
base15: &b15 {<<: [*b14], x15: [*b14, *b14, *b14, *b14]}
tree: Align
skills:
  Align: {primitive: Contribute, params: {motion: align}}

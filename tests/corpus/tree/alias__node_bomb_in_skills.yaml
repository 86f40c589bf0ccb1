skills:
  Align: {primitive: Contribute, params: {motion: align}}
  L0: &n0 {processor: Sequence, children: [Align, Align]}
  L1: &n1 {processor: Sequence, children: [*n0, *n0]}
  L2: &n2 {processor: Sequence, children: [*n1, *n1]}
  L3: &n3 {processor: Sequence, children: [*n2, *n2]}
  L4: &n4 {processor: Sequence, children: [*n3, *n3]}
  L5: &n5 {processor: Sequence, children: [*n4, *n4]}
  L6: &n6 {processor: Sequence, children: [*n5, *n5]}
  L7: &n7 {processor: Sequence, children: [*n6, *n6]}
  L8: &n8 {processor: Sequence, children: [*n7, *n7]}
  L9: &n9 {processor: Sequence, children: [*n8, *n8]}
  L10: &n10 {processor: Sequence, children: [*n9, *n9]}
  L11: &n11 {processor: Sequence, children: [*n10, *n10]}
  L12: &n12 {processor: Sequence, children: [*n11, *n11]}
  L13: &n13 {processor: Sequence, children: [*n12, *n12]}
  L14: &n14 {processor: Sequence, children: [*n13, *n13]}
  L15: &n15 {processor: Sequence, children: [*n14, *n14]}
  L16: &n16 {processor: Sequence, children: [*n15, *n15]}
  L17: &n17 {processor: Sequence, children: [*n16, *n16]}
  L18: &n18 {processor: Sequence, children: [*n17, *n17]}
  L19: &n19 {processor: Sequence, children: [*n18, *n18]}
  L20: &n20 {processor: Sequence, children: [*n19, *n19]}
  L21: &n21 {processor: Sequence, children: [*n20, *n20]}
  L22: &n22 {processor: Sequence, children: [*n21, *n21]}
  L23: &n23 {processor: Sequence, children: [*n22, *n22]}
  L24: &n24 {processor: Sequence, children: [*n23, *n23]}
tree: L24

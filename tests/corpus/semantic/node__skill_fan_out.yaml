skills:
  L9: {primitive: ConfigMotion, params: {fields: {k_3: 0.0}}}
  L8: {processor: Sequence, children: [L9, L9, L9, L9, L9, L9, L9, L9, L9, L9]}
  L7: {processor: Sequence, children: [L8, L8, L8, L8, L8, L8, L8, L8, L8, L8]}
  L6: {processor: Sequence, children: [L7, L7, L7, L7, L7, L7, L7, L7, L7, L7]}
  L5: {processor: Sequence, children: [L6, L6, L6, L6, L6, L6, L6, L6, L6, L6]}
  L4: {processor: Sequence, children: [L5, L5, L5, L5, L5, L5, L5, L5, L5, L5]}
  L3: {processor: Sequence, children: [L4, L4, L4, L4, L4, L4, L4, L4, L4, L4]}
  L2: {processor: Sequence, children: [L3, L3, L3, L3, L3, L3, L3, L3, L3, L3]}
  L1: {processor: Sequence, children: [L2, L2, L2, L2, L2, L2, L2, L2, L2, L2]}
  L0: {processor: Sequence, children: [L1, L1, L1, L1, L1, L1, L1, L1, L1, L1]}
tree: L0

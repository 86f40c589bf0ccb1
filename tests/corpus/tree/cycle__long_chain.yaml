params:
  contributions: {type: list, description: motion contributions of this tick}
  align_step_m: {type: float, default: 0.02}
skills:
  S0: {processor: Sequence, children: [S1]}
  S1: {processor: Sequence, children: [S2]}
  S2: {processor: Sequence, children: [S3]}
  S3: {processor: Sequence, children: [S4]}
  S4: {processor: Sequence, children: [S5]}
  S5: {processor: Sequence, children: [S6]}
  S6: {processor: Sequence, children: [S7]}
  S7: {processor: Sequence, children: [S8]}
  S8: {processor: Sequence, children: [S9]}
  S9: {processor: Sequence, children: [S10]}
  S10: {processor: Sequence, children: [S11]}
  S11: {processor: Sequence, children: [S12]}
  S12: {processor: Sequence, children: [S13]}
  S13: {processor: Sequence, children: [S14]}
  S14: {processor: Sequence, children: [S15]}
  S15: {processor: Sequence, children: [S16]}
  S16: {processor: Sequence, children: [S17]}
  S17: {processor: Sequence, children: [S18]}
  S18: {processor: Sequence, children: [S19]}
  S19: {processor: Sequence, children: [S20]}
  S20: {processor: Sequence, children: [S21]}
  S21: {processor: Sequence, children: [S22]}
  S22: {processor: Sequence, children: [S23]}
  S23: {processor: Sequence, children: [S24]}
  S24: {processor: Sequence, children: [S25]}
  S25: {processor: Sequence, children: [S26]}
  S26: {processor: Sequence, children: [S27]}
  S27: {processor: Sequence, children: [S28]}
  S28: {processor: Sequence, children: [S29]}
  S29: {processor: Sequence, children: [S0]}
tree: S0

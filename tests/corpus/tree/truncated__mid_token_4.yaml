params:
  contributions: {type: list, description: motion contributions of this tick}
  align_step_m: {type: float, default: 0.02}
skills:
  Done:
    primitive: Contribute
    params: {motion: stop, finish: true}
    pre:
      - {allen: [grippe
tree: "Align
  more

tree: Align

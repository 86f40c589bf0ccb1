€€tree: Align

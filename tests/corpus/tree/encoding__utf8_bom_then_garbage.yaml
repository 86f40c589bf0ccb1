ÿþtree: Align

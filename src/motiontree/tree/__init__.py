"""motiontree.tree."""

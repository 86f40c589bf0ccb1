"""motiontree.analysis."""

"""motiontree.record."""

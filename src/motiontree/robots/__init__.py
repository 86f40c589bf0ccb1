"""motiontree.robots."""

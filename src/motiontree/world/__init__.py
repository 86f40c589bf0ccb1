"""motiontree.world."""

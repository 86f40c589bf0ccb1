"""motiontree.sim."""

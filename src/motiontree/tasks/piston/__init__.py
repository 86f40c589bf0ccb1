"""motiontree.tasks.piston."""

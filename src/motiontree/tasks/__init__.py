"""motiontree.tasks."""

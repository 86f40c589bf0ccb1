"""motiontree.motion."""

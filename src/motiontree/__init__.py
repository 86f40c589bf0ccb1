"""motiontree: extended Behavior Trees superposing motion primitives into one motion generator."""

__version__ = "0.1.0"

"""motiontree: extended Behavior Trees that superpose motion primitives into one motion generator."""

__version__ = "0.1.0"

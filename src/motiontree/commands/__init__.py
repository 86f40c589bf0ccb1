"""Sub-commands of the `motiontree` CLI; each module defines ``register(subparsers)``."""

"""motiontree.tasks.piston — the paper's piston insertion (§IV) as a shipped task.

``task.yaml`` (the task file) and ``insert.yaml`` (the Insert tree) are the task; this
package holds only what a task file cannot say: the scene pieces generated from the part
dimensions (:mod:`~motiontree.tasks.piston.scene`), the Table II grid and the fault runs.
See docs/piston.md.
"""

# The Insert skill of the paper's Fig. 6 (§IV-B): a configuration Parallel of three
# branches that each contribute a partial MotionConfig, and MotionCtrl (rightmost) that
# superposes them onto the base config and hands the result to the 1 kHz controller.
#
#   Insert (ParallelFf)
#   ├── Config (ParallelFf)
#   │   ├── Branch1 (Selector): Done | Push | Align
#   │   ├── Branch2 (ForceSuccess): Shake              if WrenchNorm > 10 N and |dz| < 4 cm
#   │   └── Branch3 (ForceSuccess): CheckCollision     if WrenchNorm > 10 N and |dz| > 8 cm
#   │                               (ParallelFs: Lift | Wait 5 s)
#   └── MotionCtrl
#
# Experiments A / B / C of §IV-C run Branch1 / Branch1+2 / Branch1+2+3 of THIS file: the
# task file's variants (task.yaml, tree.variants) remove Branch2 and/or Branch3 by path.
# Signs are task-frame (z up): pushing down is c_F3 = -80 N.
params:
  gripper: {type: object, default: gripper, class: Gripper}
  piston: {type: object, default: piston, class: Piston}
  target: {type: object, default: target, class: Cylinder}
  src: {type: object, default: ft_sensor, class: Sensor}
  force_threshold_n: {type: float, default: 10.0, description: WrenchNorm threshold of Branches 2 and 3}
  shake_below_m: {type: float, default: 0.04, description: Shake only when the head is nearer the deck}
  collision_above_m: {type: float, default: 0.08, description: CheckCollision only when farther}
  done_depth_m: {type: float, default: 0.0, description: "head centre at or below the estimated deck: head bottom 25 mm in"}
  wait_s: {type: float, default: 5.0, description: CheckCollision waits this long for the rod to settle}
  base: {type: mapping, default: {v_max: 0.5, k_1: 900.0, k_2: 900.0}, description: Table I fields of the task base config (see docs/piston.md)}

skills:
  Align:
    primitive: ConfigMotion
    params: {fields: {k_3: 0.0, k_1: 1e6}}
  Push:
    primitive: ConfigMotion
    params: {fields: {k_3: 0.0, c_F3: -80.0}}
    pre:
      - {allen: [gripper, during, x, target]}
      - {allen: [gripper, during, y, target]}
  Done:
    primitive: ConfigMotion
    params: {fields: {k_3: 0.0}}
    pre: {distance: [piston, target, z, "<=", $done_depth_m]}
  Shake:
    primitive: ConfigMotion
    params: {fields: {A_F1: 10.0, f_F1: 2.0, A_F2: 10.0, f_F2: 2.0, phi_F2_deg: 90.0}}
    pre:
      - {property: [src, WrenchNorm, ">", $force_threshold_n]}
      - {abs_distance: [piston, target, z, "<", $shake_below_m]}
  Lift:
    # x_off lifts the attractor 20 cm over the task frame. Push keeps running in Branch 1
    # (pre-conditions are not re-checked), so Lift restores the vertical spring that Push
    # and Align free (k_3: a reported conflict CheckCollision wins as the rightmost writer,
    # §III-C) and cancels the push (c_F3 is additive: -80 + 80 = 0) while it runs.
    primitive: ConfigMotion
    params: {fields: {x_off: [0.0, 0.0, 0.2], k_3: 900.0, c_F3: 80.0}}
  CheckCollision:
    processor: ParallelFs
    children:
      - Lift
      - {skill: Wait, remap: {duration_s: wait_s}}
    pre:
      - {property: [src, WrenchNorm, ">", $force_threshold_n]}
      - {abs_distance: [piston, target, z, ">", $collision_above_m]}
  Branch1:
    processor: Selector
    children: [Done, Push, Align]

tree:
  processor: ParallelFf
  name: Insert
  children:
    - processor: ParallelFf
      name: Config
      children:
        - Branch1
        - {decorator: ForceSuccess, name: Branch2, child: Shake}
        - {decorator: ForceSuccess, name: Branch3, child: CheckCollision}
    - MotionCtrl

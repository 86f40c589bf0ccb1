# The fault drills (motiontree faults; docs/safety.md): the piston scene, a one-skill tree,
# the supervisor's default limits; one fault injected, judged from the truth by the drill.
task: drill
description: Fault drills in the piston scene, pressing on the deck or moving freely

params:
  offset_y_m: {type: float, default: 0.0, description: "block offset along y: the head rests on the deck edge"}
  start_above_deck_m: {type: float, default: 0.25, description: "start TCP height over the deck"}
  settle_below_m: {type: float, default: 0.0, description: "before the run the robot's impedance holds this far below the start"}

tree:
  file: drill_tree.yaml
  variants:
    push: {remove: [Drill/Circle]}
    free: {remove: [Drill/Press]}
  default_variant: push

scene:
  environment: {factory: "motiontree.tasks.piston.scene:engine_block"}
  tool:
    factory: "motiontree.tasks.piston.scene:piston_tool"
    root: gripper
    tcp: tool
    ft: ft
    hanging: [{body: rod, pivot_m: $pin_pivot_m}]
    tcp_offset_m: [0.0, 0.0, $tcp_below_flange_m]
  dimensions: "motiontree.tasks.piston.scene:dimensions"

robots:
  default: gantry
  iiwa: {mount_m: [0.0, 0.0, 0.0]}
  gantry: {mount_m: [0.5, 0.0, 0.7]}

world:
  objects:
    ft_sensor: {type: Sensor, signals: wrench}
    target: {type: Location, estimate: {site: target}}
    home: {type: Location, position_m: $home_m}
    start: {type: Location, tracks: start}            # where the tool rested when the run began

placement:
  - {body: block, offset_m: [0.0, $offset_y_m, 0.0]}

start:
  relative_to: target
  offset_m: [0.0, 0.0, $start_above_deck_m]
  settle: {below_m: $settle_below_m, duration_s: 0.5}

limits: {time_s: 2.0, tick_hz: 20.0}
safety: {torque_feedback: true}   # otherwise the supervisor's defaults (docs/safety.md)

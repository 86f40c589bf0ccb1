# Force-controlled polishing of a table top: a guarded approach until the surface pushes
# back, a constant normal press with a Lissajous pattern for a set time, then a retract.
#
#   motiontree run polish --robot gantry --press-n 15 --polish-s 6 --plot polish.png
#
# The controller knows where the surface is only from its calibration (the `surface` site
# of the table's MJCF, the estimate); the table really is `height_error_mm` higher or lower
# (drawn from the seed when not given), so the approach must find it by force. What the
# tree reads is the tick mean of the sensed F_z (the contact micro-bounces at 1 kHz on the
# stiff top; docs/tasks.md, "Signals"), never a raw sample. Success is judged from physics
# alone: the pad really touched the top for most of the polishing time, with a true mean
# normal force near the asked one, and is off the surface at the end.
task: polish
description: Polishing a table top with a constant normal force (guarded approach, press with a Lissajous pattern, retract)

params:
  press_n: {type: float, default: 15.0, min: 1.0, max: 60.0, description: "normal force to polish with, N"}
  polish_s: {type: float, default: 6.0, min: 0.5, max: 60.0, description: "how long to polish, s"}
  pattern_n: {type: float, default: 30.0, min: 0.0, max: 60.0, description: "force amplitude of the Lissajous pattern, N"}
  force_tolerance_n: {type: float, default: 3.0, min: 0.0, description: "success: the true mean press force within this of press_n, N"}
  max_lift_m: {type: float, default: 0.001, min: 0.0, description: "success: the pad's face never rose more than this over the top while pressing, m"}
  height_error_mm:
    {type: float, default: null, nullable: true, min: -20.0, max: 20.0, description: "true table height minus the calibrated one, mm (null: drawn from the seed in ±5 mm)"}

tree:
  file: polish.yaml
  params:
    press_n: -$press_n          # the MG's c_F3: the robot pushes down (task frame, z up)
    polish_s: $polish_s
    pattern_n: $pattern_n

scene:
  environment: {mjcf: table.xml}
  tool:
    mjcf: pad.xml
    root: pad_mount
    tcp: tcp                    # the centre of the pad's face
    ft: ft                      # the F/T sensor at the flange
    tcp_offset_m: [0.0, 0.0, 0.09]   # the tool data: stem + pad

robots:
  default: iiwa
  iiwa: {mount_m: [0.0, 0.0, 0.0]}
  gantry: {mount_m: [0.55, 0.0, 0.45]}   # slides at zero: flange 25 cm over the table top

world:
  classes:
    Object: Thing
    Robot: Object
    Tool: Object
    Sensor: Object
    Location: Object
    Surface: Location
  objects:
    robot: {type: Robot, position_m: [0.0, 0.0, 0.0]}
    pad: {type: Tool, parent: robot, relation: hasA, tracks: tcp, size_m: [0.06, 0.06, 0.01]}
    ft_sensor: {type: Sensor, parent: robot, relation: hasA, signals: wrench}
    surface:
      type: Surface
      estimate: {site: surface}             # the calibrated centre of the area to polish
      size_m: [0.10, 0.10, 0.0]

placement:
  # the table's true height differs from the calibration: a vertical offset, drawn when
  # not given (the approach finds the top by force either way)
  - {body: table, height_mm: $height_error_mm, height_range_mm: [-5.0, 5.0]}

start:
  # over the calibrated surface centre, up to 2 cm off it, 3-4 cm over the top (seeded)
  relative_to: surface
  disc_radius_m: 0.02
  height_m: [0.03, 0.04]

limits: {time_s: 30.0, tick_hz: 20.0}

safety:
  # the press is 15 N (up to 60 N asked); the landing of a 8 mm/s approach on the stiff top
  # reads up to ~40 N for a few 1 kHz periods. 10 ms over the limit stops the robot.
  force_limit_n: 100.0
  torque_limit_nm: 10.0
  force_limit_samples: 10

end:
  action: hold          # the root finished: hold where the tool is, with bounded force
  settle_s: 0.5

judge:
  points:
    pad: {site: tool/tcp}
    top: {site: surface}                      # the TRUE surface centre (after placement)
  contacts:
    pad_on_top: {between: [tool/pad], and: [table]}
  metrics:
    # over the ticks Press ran: the true normal force (a sample per tick) and its error to
    # the asked one, how high the pad's face rose over the true top, and what the tree
    # read (the tick mean of the sensed F_z)
    true_press_n: {truth: pad_on_top_n, while: Press}
    true_press_error_n: {truth: pad_on_top_n, target: $press_n, while: Press}
    true_press_std_n: {truth: pad_on_top_n, statistic: std, while: Press}
    press_lift_m: {truth: clearance_m, statistic: max, while: Press}
    sensed_press_n: {signal: [ft_sensor, ForceZMean], while: Press}
    sensed_press_std_n: {signal: [ft_sensor, ForceZMean], statistic: std, while: Press}
    clearance_m: {distance: [pad, top, z]}
  success:
    - {property: [probe, tree_status, "==", "SUCCESS"]}
    - {property: [probe, press_lift_m, "<=", $max_lift_m]}          # stayed on the top
    - {property: [probe, true_press_error_n, ">=", -$force_tolerance_n]}
    - {property: [probe, true_press_error_n, "<=", $force_tolerance_n]}
    - {property: [probe, clearance_m, ">=", 0.05]}                  # retracted
  after_success_s: 0.5
  error: [pad, top]
  modes:
    - {name: no_contact, when: {property: [probe, pad_on_top_ever, "==", false]}}
    - {name: contact_lost, when: {property: [probe, tree_status, "==", "FAILURE"]}}

report:
  skills: [Approach, Press, Abort, Retract]
  plot: press
  plot_options:
    force_param: press_n                 # the asked force, a dashed line
    signal: [ft_sensor, ForceZMean]      # what the tree read
    truth_force: pad_on_top_n            # what physics gave
    path_skill: Press

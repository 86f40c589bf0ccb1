# The paper's piston insertion (§IV): a robot holding a piston with a swinging connecting
# rod inserts it into the bore of an engine block whose pose it knows only roughly.
#
#   motiontree run piston --experiment C --misalignment-mm 3 --direction-deg 45 --seed 1
#
# The controller believes the block is where the CAD says (the nominal pose); the block
# really is `misalignment_mm` off in the horizontal direction `direction_deg` (drawn from
# the seed when not given) — the error of the estimate, which the controller never sees.
# Success is judged from physics alone: the piston head's bottom 20 mm below the deck.
task: piston
description: Piston insertion into an engine block (Fig. 6 Insert tree), experiments A, B, C

params:
  misalignment_mm:
    {type: float, default: 0.0, min: 0.0, max: 20.0, description: "error of the block's pose estimate, mm"}
  direction_deg:
    {type: float, default: null, nullable: true, description: "its horizontal direction, deg (null: drawn from the seed)"}

tree:
  file: ../../../src/motiontree/tasks/piston/insert.yaml
  # experiments A / B / C of §IV-C run Branch 1 / Branches 1+2 / Branches 1+2+3 of the file
  variant_option: experiment
  variants:
    A: {remove: [Insert/Config/Branch2, Insert/Config/Branch3]}
    B: {remove: [Insert/Config/Branch3]}
    C: {}
  default_variant: C

scene:
  # generated from the part dimensions (motiontree.tasks.piston.params, the one source of
  # the geometry); `--scene NAME=JSON` overrides a dimension for a run
  environment: {factory: "motiontree.tasks.piston.scene:engine_block"}
  tool:
    factory: "motiontree.tasks.piston.scene:piston_tool"
    root: gripper
    tcp: tool             # the piston-head centre
    ft: ft                # the F/T sensor at the flange
    hanging:              # the connecting rod swings on its wrist pin: load data keeps it plumb
      - {body: rod, pivot_m: $pin_pivot_m}
    tcp_offset_m: [0.0, 0.0, $tcp_below_flange_m]   # the tool data: gripper + half the head
  dimensions: "motiontree.tasks.piston.scene:dimensions"

robots:
  default: iiwa
  iiwa: {mount_m: [0.0, 0.0, 0.0]}
  gantry: {mount_m: [0.5, 0.0, 0.7]}   # slides at zero: flange 45 cm over the deck centre

world:
  classes:
    Object: Thing
    Robot: Object
    Gripper: Object
    Sensor: Object
    Workpiece: Object
    Piston: Workpiece
    ConnectingRod: Workpiece
    Fixture: Object
    MotorBlock: Fixture
    Location: Object
    Cylinder: Location
  objects:
    robot: {type: Robot, position_m: [0.0, 0.0, 0.0]}
    gripper:
      type: Gripper
      parent: robot
      relation: hasA
      tracks: tcp                                  # the sensed tool pose ...
      offset_m: [0.0, 0.0, $gripper_above_tool_m]  # ... moved up to the fingertip centre
      size_m: [$head_diameter_m, $head_diameter_m, $gripper_length_m]
    piston:
      type: Piston
      parent: gripper
      position_m: [0.0, 0.0, $piston_below_gripper_m]
      size_m: [$head_diameter_m, $head_diameter_m, $head_height_m]
    rod:
      type: ConnectingRod
      parent: piston
      relation: hasA
      position_m: [0.0, 0.0, $rod_below_piston_m]   # hanging plumb: the robot cannot sense it
      size_m: [0.02, 0.02, $rod_length_m]
    ft_sensor: {type: Sensor, parent: robot, relation: hasA, signals: wrench}  # the paper's src
    target:
      type: Cylinder
      estimate: {site: target}                     # the bore opening, where the CAD says
      size_m: [$opening_diameter_m, $opening_diameter_m, $bore_depth_m]

placement:
  - {body: block, magnitude_mm: $misalignment_mm, direction_deg: $direction_deg}

start:
  # above the estimated opening, up to 5 cm off its axis, 20-24 cm up (seeded): the Align
  # motion differs per trial and so does the rod swing it excites
  relative_to: target
  disc_radius_m: 0.05
  height_m: [0.20, 0.24]

limits: {time_s: 60.0, tick_hz: 20.0}

safety:
  # measured on the task (docs/piston.md, "Safety limits"): impacts of the head on the deck
  # read 0.5-2.2 kN for one to four 1 kHz periods; the push is 80 N. The limit stays 40 N
  # over the push, below the MG's F_max = 150 N, and rides through 10 ms of overload.
  force_limit_n: 120.0
  torque_limit_nm: 15.0
  force_limit_samples: 10
  tree_deadline_ticks: 4
  min_tree_deadline_s: 0.2

judge:
  points:
    head: {site: tool/tool}
    head_bottom: {site: tool/head_bottom}
    deck: {site: target}                           # the TRUE opening centre on the deck top
  contacts:
    rod_block_contact: {between: [tool/rod]}
    head_bore_contact: {between: [tool/piston]}
  joints: {rod_angle_rad: pin}
  metrics:
    head_depth_m: {distance: [deck, head_bottom, z]}
  success: {distance: [head_bottom, deck, z, "<=", -0.020]}   # the head 20 mm into the bore
  after_success_s: .NaN
  error: [head, deck]
  modes:
    - {name: rod_hit, when: {property: [probe, rod_block_contact_ever, "==", true]}}
    - {name: head_on_deck, when: {property: [probe, head_bore_contact, "==", true]}}

report:
  skills: [Insert, Align, Push, Done, Shake, CheckCollision]
  plot: fig8
  plot_options: {force_limit_param: force_threshold_n}

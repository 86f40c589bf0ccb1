# A force-controlled surface polish: a guarded approach until contact, then a constant
# press with a Lissajous pattern for a set time, then a retract. If contact is lost while
# pressing (the hold condition on the tick-mean normal force), the press is preempted and
# the tool retracts at once; the tree then answers FAILURE.
#
#   Polish (ParallelFs: ends when Motion ends)
#   ├── Motion (SerialStar)
#   │   ├── Approach (ParallelFs): WaitUntil contact (or time out) | GuardedMotion down
#   │   ├── Work (SelectorStar)
#   │   │   ├── Press (ParallelFs, hold: in contact): Wait | GuardedMotion press | Lissajous
#   │   │   └── Abort: Inverter(Retract)          contact lost: retract, then fail
#   │   └── Retract (ParallelFs): Wait | Withdrawal
#   └── MotionCtrl                               goal: the estimated surface centre
#
# Forces are task-frame (z up). The MG's force fields are what the robot applies (pressing
# down is negative); the sensed wrench is what the environment exerts on the tool (the
# surface pushing back is positive F_z).
params:
  src: {type: object, default: ft_sensor, class: Sensor}
  surface: {type: object, default: surface, class: Surface}
  press_n: {type: float, default: -15.0, description: "normal force while polishing, N"}
  approach_n: {type: float, default: -20.0, description: "force of the guarded approach, N"}
  approach_m_s: {type: float, default: 0.06, description: "v_max of the approach (20 N: ~8 mm/s)"}
  contact_n: {type: float, default: 5.0, description: "contact is made when the surface pushes back (tick-mean F_z) more than this, N"}
  lost_n: {type: float, default: 3.0, description: "contact is lost when the tick-mean F_z falls below this, N"}
  approach_timeout_s: {type: float, default: 8.0, description: "no contact by then: give up"}
  polish_s: {type: float, default: 6.0, description: "how long to polish, s"}
  pattern_n: {type: float, default: 30.0, description: "force amplitude of the Lissajous pattern, N"}
  pattern_hz: {type: float, default: 0.5, description: "its first-axis frequency, Hz"}
  retract_m: {type: float, default: 0.08, description: "retract this far over the surface, m"}
  retract_s: {type: float, default: 1.5, description: "time given to the retract, s"}
  base: {type: mapping, default: {k_1: 600.0, k_2: 600.0}, description: "Table I fields of the base config"}

skills:
  # In each ParallelFs the deciding child comes first: when it finishes, the motions after it
  # are not ticked, so they contribute nothing to that tick (a contribution made earlier in
  # the tick would stay in it: Descend's -20 N on top of Press's -15 N for 50 ms at contact;
  # docs/semantics.md, "Per-tick channels"; `motiontree check polish` lists the combinations).
  Approach:
    processor: ParallelFs
    children:
      - skill: WaitUntil
        name: Contact
        params:
          until: {property: [src, ForceZMean, ">", $contact_n]}
          timeout_s: $approach_timeout_s
      - {skill: GuardedMotion, name: Descend, params: {force_n: $approach_n, speed_m_s: $approach_m_s}}
  Press:
    processor: ParallelFs
    hold: {property: [src, ForceZMean, ">", $lost_n]}
    children:
      - {skill: Wait, name: Polishing, params: {duration_s: $polish_s}}
      - {skill: GuardedMotion, name: Normal, params: {force_n: $press_n}}
      - {skill: LissajousSearch, name: Pattern, params: {amplitude_n: $pattern_n, frequency_hz: $pattern_hz}}
  Retract:
    processor: ParallelFs
    children:
      - {skill: Wait, name: Settle, params: {duration_s: $retract_s}}
      - {skill: Withdrawal, name: Lift, params: {offset_m: [0.0, 0.0, $retract_m]}}

tree:
  processor: ParallelFs
  name: Polish
  children:
    - processor: SerialStar
      name: Motion
      children:
        - Approach
        - processor: SelectorStar
          name: Work
          children:
            - Press
            - {decorator: Inverter, name: Abort, child: Retract}
        - Retract
    - {skill: MotionCtrl, params: {target: $surface, base: $base}}

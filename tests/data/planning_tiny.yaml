# The planner's test problem: two variables of a short motion (tests/data/motion_tiny.yaml), a few dozen
# evaluations of a quarter-second co-simulation each.
format: 1
scenario: ../../scenarios/sitting_sideways.yaml
motion: motion_tiny.yaml
goal: {root_displacement_m: [0.0, -0.004]}
evaluation: {cycles: 1, end_hold_s: 0.05}
variables:
  - {name: sway, lower: -0.01, upper: 0.0, keys: {cycle.0.root.1: 0.5, cycle.1.root.1: 1}}
  - {name: push_Nm, lower: -10, upper: 10, initial: 0, keys: {cycle.0.tau.RARM_JOINT2: 1, cycle.0.tau.LARM_JOINT2: 1}}
search:
  seed: 3
  stages:
    - {algorithm: isres, evaluations: 12, population: 4}
    - {algorithm: sbplx, evaluations: 4}

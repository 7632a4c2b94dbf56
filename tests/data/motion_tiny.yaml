# A short motion for the planner's tests: the pelvis shifts sideways while sitting on all contacts.
format: 1
dt: 0.002
ramp_s: 0.05
setup:
  - {t: 0.0, contacts: [rarm_palm, larm_palm, rleg_thigh_back, lleg_thigh_back]}
cycles: 2
cycle:
  - {t: 0.1, root: [0.0, -0.005, 0.0]}
  - {t: 0.2, root: [0.0, 0.0, 0.0]}
end_hold_s: 0.05

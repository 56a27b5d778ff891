# A sphere world for harmonic_nav_plan --world ... --planner navfunction (format: docs/global_planning.md).
# One disc obstacle off-centre with the goal close to the boundary behind it: k = 1 leaves a
# spurious minimum in the obstacle's shadow near (-4.7, 0); the k search settles on k = 2.
boundary: {centre: [0, 0], radius: 10}
obstacles:
  - {centre: [3, 0], radius: 2}
start: [-7, 1]
goal: [8, 0]

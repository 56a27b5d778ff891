# Six disc obstacles in a 10 m disc (harmonic_nav_plan --world ... --planner navfunction).
boundary: {centre: [0, 0], radius: 10}
obstacles:
  - {centre: [-4, 3], radius: 1.5}
  - {centre: [0, 5], radius: 1.2}
  - {centre: [4, 2], radius: 2}
  - {centre: [-2, -3], radius: 1.8}
  - {centre: [3, -4.5], radius: 1.3}
  - {centre: [-6.5, -2], radius: 1}
start: [-8, 4]
goal: [7, -1]

format: routetools.world
version: 1
name: cfg04_sharp_turns
size: [200.0, 200.0]
base: {x: 20, y: 20, radius: 3.0}
resource: {x: 40, y: 175, radius: 2.0}
landmarks:
- {id: 1, x: 60, y: 35, radius: 3}
- {id: 2, x: 110, y: 45, radius: 3}
- {id: 3, x: 150, y: 75, radius: 3}
- {id: 4, x: 120, y: 110, radius: 3}
- {id: 5, x: 70, y: 120, radius: 3}
- {id: 6, x: 40, y: 145, radius: 3}
- {id: 7, x: 25, y: 60, radius: 3}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

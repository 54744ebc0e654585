format: routetools.world
version: 1
name: cfg08_groups
size: [200.0, 200.0]
base: {x: 170, y: 30, radius: 3.0}
resource: {x: 30, y: 170, radius: 2.0}
landmarks:
- {id: 1, x: 140, y: 55, radius: 2}
- {id: 2, x: 145, y: 60, radius: 2}
- {id: 3, x: 105, y: 70, radius: 2}
- {id: 3, x: 100, y: 75, radius: 2}
- {id: 4, x: 104, y: 80, radius: 2}
- {id: 5, x: 80, y: 105, radius: 2}
- {id: 6, x: 86, y: 110, radius: 2}
- {id: 7, x: 50, y: 130, radius: 2}
- {id: 8, x: 45, y: 124, radius: 2}
- {id: 9, x: 120, y: 120, radius: 3}
- {id: 1, x: 60, y: 80, radius: 3}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

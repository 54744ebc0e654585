format: routetools.world
version: 1
name: cfg05_repeated_ids
size: [200.0, 200.0]
base: {x: 20, y: 100, radius: 3.0}
resource: {x: 180, y: 100, radius: 2.0}
landmarks:
- {id: 1, x: 50, y: 110, radius: 3}
- {id: 1, x: 80, y: 90, radius: 3}
- {id: 1, x: 110, y: 112, radius: 3}
- {id: 1, x: 140, y: 88, radius: 3}
- {id: 1, x: 60, y: 70, radius: 3}
- {id: 1, x: 95, y: 140, radius: 3}
- {id: 1, x: 130, y: 60, radius: 3}
- {id: 1, x: 160, y: 130, radius: 3}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

format: routetools.world
version: 1
name: cfg03_straight
size: [200.0, 200.0]
base: {x: 100, y: 20, radius: 3.0}
resource: {x: 100, y: 182, radius: 2.0}
landmarks:
- {id: 1, x: 106, y: 50, radius: 3}
- {id: 2, x: 94, y: 80, radius: 3}
- {id: 3, x: 106, y: 110, radius: 3}
- {id: 4, x: 94, y: 140, radius: 3}
- {id: 5, x: 60, y: 60, radius: 3}
- {id: 6, x: 140, y: 100, radius: 3}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

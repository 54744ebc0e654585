format: routetools.world
version: 1
name: cfg01_sparse
size: [200.0, 200.0]
base: {x: 30, y: 30, radius: 3.0}
resource: {x: 160, y: 150, radius: 2.0}
landmarks:
- {id: 1, x: 50, y: 60, radius: 3}
- {id: 2, x: 80, y: 80, radius: 3}
- {id: 3, x: 110, y: 100, radius: 3}
- {id: 4, x: 130, y: 130, radius: 3}
- {id: 5, x: 75, y: 40, radius: 3}
- {id: 6, x: 40, y: 100, radius: 3}
- {id: 7, x: 150, y: 90, radius: 3}
- {id: 8, x: 100, y: 150, radius: 3}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

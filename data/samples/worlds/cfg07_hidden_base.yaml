format: routetools.world
version: 1
name: cfg07_hidden_base
size: [200.0, 200.0]
base: {x: 20, y: 20, radius: 3.0}
resource: {x: 150, y: 160, radius: 2.0}
landmarks:
- {id: 1, x: 110, y: 90, radius: 3}
- {id: 2, x: 130, y: 120, radius: 3}
- {id: 3, x: 90, y: 130, radius: 3}
- {id: 4, x: 160, y: 110, radius: 3}
- {id: 5, x: 120, y: 170, radius: 3}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

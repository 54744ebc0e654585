format: routetools.world
version: 1
name: cfg10_mixed
size: [200.0, 200.0]
base: {x: 130.9, y: 49.7, radius: 3.0}
resource: {x: 66.5, y: 152.7, radius: 2.0}
landmarks:
- {id: 2, x: 37.0, y: 25.9, radius: 4.0}
- {id: 2, x: 41.9, y: 115.6, radius: 2.7}
- {id: 7, x: 30.5, y: 111.6, radius: 3.2}
- {id: 1, x: 183.7, y: 152.7, radius: 2.9}
- {id: 7, x: 69.3, y: 48.3, radius: 3.2}
- {id: 4, x: 166.0, y: 49.5, radius: 2.6}
- {id: 1, x: 154.1, y: 59.2, radius: 2.5}
- {id: 3, x: 94.2, y: 58.5, radius: 2.1}
- {id: 3, x: 94.4, y: 181.8, radius: 3.0}
- {id: 9, x: 55.2, y: 44.5, radius: 2.2}
- {id: 1, x: 109.5, y: 77.4, radius: 3.8}
- {id: 8, x: 134.5, y: 71.3, radius: 2.0}
- {id: 6, x: 60.5, y: 56.2, radius: 2.7}
- {id: 6, x: 86.9, y: 47.5, radius: 2.7}
- {id: 4, x: 178.1, y: 20.5, radius: 2.8}
- {id: 3, x: 117.3, y: 19.4, radius: 3.0}
- {id: 1, x: 21.5, y: 13.4, radius: 2.5}
- {id: 3, x: 163.2, y: 14.4, radius: 2.8}
- {id: 7, x: 92.4, y: 115.7, radius: 3.4}
- {id: 2, x: 78.8, y: 84.1, radius: 3.6}
- {id: 3, x: 57.9, y: 88.8, radius: 3.1}
- {id: 2, x: 29.7, y: 61.2, radius: 3.4}
- {id: 1, x: 144.2, y: 61.3, radius: 2.4}
- {id: 9, x: 119.9, y: 101.0, radius: 2.6}
- {id: 4, x: 173.3, y: 55.4, radius: 2.0}
obstacles:
- {x: 160.6, y: 120.1, radius: 3.7}
- {x: 171.3, y: 101.7, radius: 4.9}
- {x: 124.7, y: 123.7, radius: 3.4}
- {x: 111.1, y: 47.9, radius: 5.8}
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

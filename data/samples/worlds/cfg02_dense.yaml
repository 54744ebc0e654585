format: routetools.world
version: 1
name: cfg02_dense
size: [200.0, 200.0]
base: {x: 30, y: 170, radius: 3.0}
resource: {x: 170, y: 30, radius: 2.0}
landmarks:
- {id: 5, x: 58.0, y: 64.5, radius: 3.2}
- {id: 1, x: 117.6, y: 140.2, radius: 2.3}
- {id: 3, x: 21.7, y: 60.4, radius: 3.0}
- {id: 6, x: 38.4, y: 88.1, radius: 3.0}
- {id: 8, x: 86.4, y: 123.4, radius: 3.5}
- {id: 7, x: 80.9, y: 45.0, radius: 2.5}
- {id: 9, x: 101.9, y: 168.9, radius: 3.2}
- {id: 3, x: 174.7, y: 94.9, radius: 3.0}
- {id: 5, x: 30.9, y: 30.4, radius: 2.3}
- {id: 8, x: 131.6, y: 161.5, radius: 3.0}
- {id: 5, x: 83.6, y: 102.9, radius: 2.9}
- {id: 8, x: 89.1, y: 169.0, radius: 2.9}
- {id: 6, x: 158.0, y: 99.7, radius: 3.0}
- {id: 4, x: 104.0, y: 50.1, radius: 2.2}
- {id: 3, x: 18.8, y: 135.5, radius: 2.7}
- {id: 9, x: 159.0, y: 79.8, radius: 3.5}
- {id: 8, x: 46.5, y: 42.2, radius: 2.3}
- {id: 6, x: 31.8, y: 15.5, radius: 3.2}
- {id: 8, x: 121.2, y: 100.7, radius: 3.4}
- {id: 7, x: 113.1, y: 120.6, radius: 2.8}
- {id: 9, x: 181.8, y: 51.9, radius: 3.0}
- {id: 5, x: 150.1, y: 14.3, radius: 2.4}
- {id: 8, x: 13.7, y: 157.6, radius: 2.2}
- {id: 1, x: 20.6, y: 80.6, radius: 2.5}
- {id: 9, x: 104.1, y: 13.2, radius: 2.2}
- {id: 2, x: 89.5, y: 65.2, radius: 2.9}
- {id: 3, x: 62.2, y: 172.1, radius: 3.4}
- {id: 1, x: 48.8, y: 111.1, radius: 3.2}
- {id: 1, x: 23.3, y: 44.5, radius: 2.7}
- {id: 7, x: 171.0, y: 164.6, radius: 3.2}
- {id: 8, x: 79.9, y: 90.6, radius: 3.2}
- {id: 8, x: 108.2, y: 151.5, radius: 2.6}
- {id: 8, x: 183.5, y: 118.5, radius: 3.5}
- {id: 1, x: 167.4, y: 110.5, radius: 3.1}
- {id: 2, x: 130.1, y: 48.1, radius: 2.4}
- {id: 5, x: 75.4, y: 134.7, radius: 2.1}
- {id: 4, x: 181.1, y: 137.0, radius: 3.1}
- {id: 9, x: 64.0, y: 126.6, radius: 3.4}
- {id: 1, x: 39.0, y: 103.2, radius: 3.0}
- {id: 5, x: 158.0, y: 181.5, radius: 2.0}
- {id: 9, x: 150.9, y: 140.1, radius: 3.4}
- {id: 3, x: 61.9, y: 97.8, radius: 3.3}
- {id: 3, x: 152.6, y: 120.2, radius: 2.4}
- {id: 9, x: 58.7, y: 14.1, radius: 3.3}
- {id: 8, x: 181.6, y: 185.9, radius: 2.4}
obstacles: []
animat: {fov_deg: 120.0, range: 60.0, speed: 0.5, turn_deg: 1.5, radius: 1.0, compass_noise_deg: 2.0,
  bearing_noise_deg: 0.5, distance_noise: 0.02, odometry_noise: 0.02, odometry_bias: 0.05,
  odometry_drift_deg: 3.0, odometry_drift_ticks: 500.0}

image_width: 640
image_height: 480
camera_name: routetools_render
camera_matrix:
  rows: 3
  cols: 3
  data: [184.7520861406803, 0.0, 320.0, 0.0, 184.7520861406803, 240.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]

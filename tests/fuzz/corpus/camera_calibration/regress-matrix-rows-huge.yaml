%YAML:1.0
---
image_width: 32
image_height: 24
camera_matrix: !!opencv-matrix
   rows:F3
   cols: 3
   dt: d
   data: [ 3.0500000000000000e+01, 0., 1.5800000000000001e+01, 0.,
       3.0199999999999999e+01, 1.1400000000000000e+01, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -2.0000000000000001e-01, 5.0000000000000003e-02,
       1.0000000000000000e-03, -1.0000000000000000e-03, 0. ]
avg_reprojection_erro˜: 2.9999999999999999e-01
nr_of_frames1.5800000ce: fuzz seed

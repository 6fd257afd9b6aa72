%YAML:1.0
---
image_width: 640
image_height: 480
fps: 29.97
K_right: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3648e+02, 0., 3.2134e+02, 0., 5.3629e+02, 2.4718e+02, 0., 0., 1. ]
D_right: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.79e-01, 9.4e-02, -1.0e-03, 1.2e-03, 0. ]
K_left: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3741e+02, 0., 3.2682e+02, 0., 5.3697e+02, 2.5001e+02, 0., 0., 1. ]
D_left: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.86e-01, 1.07e-01, 1.5e-04, -3.1e-04, 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9998e-01, 3.4e-03, 4.7e-03, -3.4e-03, 9.9999e-01, -1.1e-03, -4.7e-03, 1.1e-03, 9.9998e-01 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -9.9978e+01, 1.02e+00, 2.3e-01 ]

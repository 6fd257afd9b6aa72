%YAML:1.0
---
image_width: 1392
image_height: 1040
fps: 30.
K_right: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1400., 0., 6.9550000000000000e+02, 0., 1400.,
       5.1950000000000000e+02, 0., 0., 1. ]
D_right: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K_left: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1400., 0., 6.9550000000000000e+02, 0., 1400.,
       5.1950000000000000e+02, 0., 0., 1. ]
D_left: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.6592582628906831e-01, 0., -2.5881904510252074e-01, 0., 1.,
       0., 2.5881904510252074e-01, 0., 9.6592582628906831e-01 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.9318516525781365e+02, 0., 5.1763809020504148e+01 ]

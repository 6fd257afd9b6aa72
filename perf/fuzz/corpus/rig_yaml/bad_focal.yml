%YAML:1.0
---
image_width: 640
image_height: 480
fps: 30
K_right: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ .nan, 0., 320., 0., 0., 240., 0., 0., 1. ]
D_right: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]

%YAML:1.0
image_width: 640
image_height: 480
fps: 30
K_right: !!opencv-matrix
   rows: 100000
   cols: 100000
   dt: d
   data: [ 1 ]

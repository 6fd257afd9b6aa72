%YAML:1.0
image_width: 320
image_height: 240
fps: 60
K_right: !!opencv-matrix {rows: 3, cols: 3, dt: f, data: [300, 0, 160, 0, 300, 120, 0, 0, 1]}
D_right: !!opencv-matrix {rows: 5, cols: 1, dt: f, data: [0, 0, 0, 0, 0]}
K_left: !!opencv-matrix {rows: 1, cols: 9, dt: d, data: [300, 0, 160, 0, 300, 120, 0, 0, 1]}
D_left: !!opencv-matrix {rows: 1, cols: 5, dt: i, data: [0, 0, 0, 0, 0]}
R: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
T: !!opencv-matrix {rows: 3, cols: 1, dt: d, data: [-60, 0, 0]}

%YAML:1.0
---
!!opencv-matrixzones:
   -
      radius_deg: 9.
ab:  -
      radius_deg: 7.

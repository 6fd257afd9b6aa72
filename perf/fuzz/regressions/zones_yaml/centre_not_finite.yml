%YAML:1.0
zones:
   - { name: road_center, center: [ 0, -927, -1e999 ], radius_deg: 9 }

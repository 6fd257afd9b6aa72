%YAML:1.0
---
zones:
   - { name: road_center, center: [ 0, -927, -2103 ], radius_deg: 9 }
   - { name: "radio", center: [ -300.5, 250, 100 ], radius_deg: 12.5 }

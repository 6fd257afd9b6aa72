%YAML:1.0
---
zones:
   -
      name: road_center
      center: [ 0., -927., -2103. ]
      radius_deg: 9.
   -
      name: road_left
      center: [ 1250., -879., -2119. ]
      radius_deg: 8.
   -
      name: road_right
      center: [ -1250., -879., -2119. ]
      radius_deg: 8.
   -
      name: mirror_left
      center: [ 900., -90., 148. ]
      radius_deg: 8.
   -
      name: mirror_right
      center: [ -2200., -276., -422. ]
      radius_deg: 7.
   -
      name: dashboard
      center: [ 0., 199., 2. ]
      radius_deg: 8.
   -
      name: gps
      center: [ -480., 113., 30. ]
      radius_deg: 8.
   -
      name: phone
      center: [ -250., 409., 197. ]
      radius_deg: 10.
   -
      name: tachograph
      center: [ -650., -554., 404. ]
      radius_deg: 8.

%YAML:1.0
---
zones:
   -
      name: phone
      center: [ -250., 409. ]
      radius_deg: 200

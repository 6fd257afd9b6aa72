%YAML:1.0
zones: [ x ]
r:!!binary 1, ols: 1, rix {rows: 3, cols: 40

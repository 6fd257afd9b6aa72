%YAML:1.
r:!!binary 1, ols: 1, rix {rows: 3, cols: 40

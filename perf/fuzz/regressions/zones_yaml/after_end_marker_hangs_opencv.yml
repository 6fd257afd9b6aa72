%YAML:1.
s:}
...-

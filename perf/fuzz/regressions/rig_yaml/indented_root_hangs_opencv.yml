%YAML:1.
 -n
.
 -
# expect: 7:1: malformed YAML: end of sequence flow not found
# schema: unparsable
guideway: 1
name: bad-malformed
fixed:
  k: [1, 3

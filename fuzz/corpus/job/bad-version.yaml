# expect: 3:11: guideway: expected format version 1, got "2"
# schema: reject
guideway: 2
name: bad-version
fixed: {Vc: 1.0}

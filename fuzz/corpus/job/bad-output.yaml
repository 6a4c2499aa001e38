# expect: 6:15: outputs[1]: unknown output "Mtmm" of a response study; did you mean "Mtm"?
# schema: reject
guideway: 1
name: bad-output
fixed: {Vc: 1.0}
outputs: [Ym, Mtmm]

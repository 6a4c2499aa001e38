# Seed Appendix F / Step 2-3: k = 3, Vc = 0.66, La = 0.5, Lp = 0.3, 150 mph over 100 ft spans.
guideway: 1
name: appendix-f
study: response
fixed:
  k: 3
  Vc: 0.66
  La: 0.5
  Lp: 0.3
  xi_m: 0
  xi_v: 0.25
  K: 10
  Mu: 0
  Iv: 1
  harmonics: 6
outputs: [af, bf, ar, br, rms_front, rms_rear, freq_ratio]

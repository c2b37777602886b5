# The README's first command: `runner experiments/quickstart.yaml` (a few minutes on 2 cores).
# Knot probability of a fiber in the ABC flow L7 for three lengths λ at Γ = 1e-3, sized from
# the committed fig5/fig6/stress runs (about 0.017, 0.03 and 0.05 knotting events per turnover
# time at λ = 6, 8, 10) for some 10, 20 and 25 knotting events at λ = 6, 8 and 10.
name: quickstart
title: "Quickstart: knot probability versus fiber length in the flow L7"
description: >
  A small version of the paper's Figure 2(b): four realizations per length, some 10, 20 and 25
  knotting events at λ = 6, 8 and 10, enough to set its points beside the paper's law
  (their 95 % intervals say how far they can test it) and to exercise the whole pipeline
  (simulate, analyse, cache, report).
scene:
  flow: L7
  stokes: 1.0e-2
  rigidity: 1.0e-3
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
  points_per_length: 64     # N = 64 λ: 384 points at λ = 6
run:
  duration: 300             # turnover times per realization
  transient: 10             # the initial straight fiber is not analysed
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 50
analysis:
  closure: minimally_interfering
  locate: true
sweep:
  length: [6, 8, 10]
report:
  fits: [length_power_law]
profiles:
  quick:
    run:
      duration: 50
      realizations: 2
  local:
    run:
      duration: 2000
      realizations: 8
      checkpoint_every: 100

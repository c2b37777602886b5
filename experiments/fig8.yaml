# Paper Figure 8 (appendix): knot probability versus the fiber radius r0 at λ = 4, Γ = 1e-3,
# flow L7. Contact acts below 2 r0, so the grid spacing must stay below 2 r0: the points per
# unit length are zipped with the radius to keep ds/r0 = 1.5625, as at r0 = 0.01 with 64.
name: fig8
title: "Knot probability versus the fiber radius r0 (λ = 4, Γ = 1e-3, flow L7)"
description: >
  Favier, Appendix figure on r0. Thinner fibers need finer grids (the grid-spacing rule), so the
  cost grows as 1/r0.
default_profile: local
scene:
  flow: L7
  length: 4
  rigidity: 1.0e-3
  stokes: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
run:
  duration: 1000
  transient: 5
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: true
combine: zip
sweep:
  radius: [5.0e-3, 1.0e-2, 2.0e-2, 4.0e-2]
  points_per_length: [128, 64, 32, 16]
profiles:
  paper:
    run:
      duration: 10000
      transient: 0
      realizations: 512
      checkpoint_every: 500
  # N = 512, 256, 128, 64: ~(96 + 48 + 24 + 12) s of CPU per realization per 1000 turnover
  # times: ~12 min of CPU, ~6 min on 2 cores.
  local: {}
  quick:
    run:
      duration: 100
      realizations: 1
      checkpoint_every: 25
    sweep:
      radius: [1.0e-2, 2.0e-2]
      points_per_length: [64, 32]

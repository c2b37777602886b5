# Paper Figure 8 (appendix): knot probability versus the fiber radius r0 at λ = 4, Γ = 1e-3,
# flow L7. Contact acts below 2 r0, so the grid spacing must stay below 2 r0: the points per
# unit length are zipped with the radius to keep ds/r0 = 1.5625 (as at r0 = 0.01 with 64) where
# r0 < 0.01, and never fall below the default 64: at 16 per unit length (r0 = 0.04) every
# realization failed on the stretch bound within 13 turnover times (numerics-3), because a
# coarse grid resolves neither the bending of a Γ = 1e-3 fiber nor its tension.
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
  points_per_length: [128, 64, 64, 64]
profiles:
  paper:
    run:
      duration: 10000
      transient: 0
      realizations: 512
      checkpoint_every: 500
  # N = 512, 256, 256, 256: ~(96 + 3 × 48) s of CPU per realization per 1000 turnover times:
  # ~16 min of CPU, ~8 min on 2 cores.
  local: {}
  quick:
    run:
      duration: 100
      realizations: 1
      checkpoint_every: 25
    sweep:
      radius: [1.0e-2, 2.0e-2]
      points_per_length: [64, 64]

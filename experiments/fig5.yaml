# Paper Figure 5: the role of contact forces. (a) knot probability versus λ with and without
# contact (Γ = 1e-3, flow L7); (b) PDF of knot lifetimes at λ = 12.
name: fig5
title: "Contact forces: knot probability and lifetimes with and without contact"
description: >
  Favier, the figure on contact forces. `contact_force: off` is a "ghost" fiber that may cross
  itself. Lifetimes come from the per-sample knot series of each realization.
default_profile: local
scene:
  flow: L7
  stokes: 1.0e-2
  rigidity: 1.0e-3
  radius: 1.0e-2
  penalty: 1.0e+3
  points_per_length: 64
run:
  duration: 1000
  transient: 5
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: true
sweep:
  contact_force: [1.0e+3, off]
  length: [3, 4, 5, 6, 8, 10, 12]
report:
  fits: [length_power_law]
profiles:
  paper:
    # The paper's resolution, 128 points per unit length: P depends on it (twice the P at
    # 128 as at 64 at λ = 6: resolution.yaml, profile `full_at_6`).
    scene:
      points_per_length: 128
    run:
      duration: 10000
      transient: 0
      realizations: 512
      checkpoint_every: 500
    sweep:
      length: [2.5, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
  # Costed by `runner plan` (numerics-3): contact on ~(35 + 54 + 77 + 103 + 168 + 336) s and
  # off ~(19 + 26 + 32 + 38 + 51 + 77) s per realization per 800 turnover times; at 700 and 4
  # realizations, ~59 min of CPU, ~30 min on 2 cores. λ = 10 is left out for the budget; six
  # lengths stay on each curve, at least five with knots (λc ≈ 2.1 and 2.35), as the power-law
  # fit needs, and λ = 12 stays for the lifetime PDF.
  local:
    run:
      duration: 700
    sweep:
      length: [3, 4, 5, 6, 8, 12]
  quick:
    run:
      duration: 100
      realizations: 1
      checkpoint_every: 25
    sweep:
      length: [4, 6]

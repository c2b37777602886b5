# Paper Figure 4 (knot probability versus the flow's finite-time Lyapunov exponent): the 14 ABC
# flows of Table I at λ = 4, Γ = 2e-3.
name: fig4
title: "Knot probability in 14 ABC flows (λ = 4, Γ = 2e-3)"
description: >
  Favier, the figure of knot probability versus FTLE: RF, 111 and L1 … L12 of Table I, each
  flow normalised to A² + B² + C² = 1.
default_profile: local
scene:
  stokes: 1.0e-2
  rigidity: 2.0e-3
  length: 4
  radius: 1.0e-2
  contact_force: 1.0e+3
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
  flow: [RF, 111, L1, L2, L3, L4, L5, L6, L7, L8, L9, L10, L11, L12]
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
  # 14 flows × 4 realizations × 900 turnover times at λ = 4, ~68 s of CPU per 1000 (`runner
  # plan`, numerics-3): ~57 min of CPU, ~29 min on 2 cores. P at λ = 4, Γ = 2e-3 is of order
  # 1e-3 in L7, so the local profile catches a few knotting events per flow at most: it can
  # rank flows only where they differ by much more than that.
  local:
    run:
      duration: 900
  quick:
    run:
      duration: 50
      realizations: 1
      checkpoint_every: 25

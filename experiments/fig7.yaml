# Paper Figure 7: composite knots (3_1#5_2 in the paper) at λ = 7, Γ = 1e-3, flow L7.
name: fig7
title: "Composite knots at λ = 7 (Γ = 1e-3, flow L7)"
description: >
  Favier, Figure 7. The report counts the composite knots seen and shows an example conformation
  (knotted portion in red).
default_profile: local
scene:
  flow: L7
  length: 7
  rigidity: 1.0e-3
  stokes: 1.0e-2
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
  points_per_length: 64
run:
  duration: 2000
  transient: 5
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: true
  snapshots: 12
report:
  panels: [composite_knots]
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
  # ~84 s of CPU per realization per 1000 turnover times at N = 448: ~11 min of CPU, ~6 min
  # on 2 cores.
  local: {}
  quick:
    run:
      duration: 100
      realizations: 1
      checkpoint_every: 25

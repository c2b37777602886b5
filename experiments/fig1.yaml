# Paper Figure 1: an example at λ = 6, Γ = 1e-3, flow L7: (a) three conformations with the
# knotted portion in red, (b) the kymograph (arc length versus time, knotted part in red) with
# dotted lines at the times of the conformations.
name: fig1
title: "An example: a fiber of length λ = 6 in the flow L7 (Γ = 1e-3)"
description: >
  Favier, Figure 1. One long realization is enough for the figure; the local profile runs four
  so that the report can pick one that knots.
default_profile: local
scene:
  flow: L7
  length: 6
  rigidity: 1.0e-3
  stokes: 1.0e-2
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
  snapshots: 12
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
  # ~72 s of CPU per realization per 1000 turnover times at N = 384: ~5 min of CPU, ~2.5 min
  # on 2 cores.
  local: {}
  quick:
    run:
      duration: 100
      realizations: 1
      checkpoint_every: 25

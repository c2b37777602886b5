# Issue 10: the overdamped model (St = 0) at twice the standard step, for the equivalence test
# against `fine` of experiments/convergence.yaml (same physics otherwise). Profiles and their
# arithmetic as there.
name: convergence_overdamped
title: "Knot probability of the overdamped model (St = 0) at dt = 4e-3 (λ = 6, Γ = 1e-3, L7)"
description: >
  The overdamped model at the standard resolution and twice its step. Equivalence against `fine` is judged by runner
  converge with a margin of ±20 % of P.
default_profile: local
scene:
  flow: L7
  length: 6
  rigidity: 1.0e-3
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
  stokes: 0
  dt: 4.0e-3
run:
  duration: 2000
  transient: 10
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: false
profiles:
  paper:
    run:
      duration: 10000
      realizations: 512
  # As convergence.yaml's `equivalence` (128 × 4000 turnover times, ~7.5 h of CPU at 0.053 s).
  equivalence:
    run:
      duration: 4000
      realizations: 128
      checkpoint_every: 500
  local: {}
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 50

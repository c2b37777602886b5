# Issue 10, knot-probability part: P at λ = 6, Γ = 1e-3, L7 (P ≈ 1e-2 there) for each accuracy
# preset (the overdamped model at a larger step: experiments/convergence_overdamped.yaml). `runner converge
# experiments/studies/convergence_orders.yaml` reads these realizations from the cache and tests each
# point's P for equivalence with `fine` (±20 %, two one-sided tests at 5 %).
# Arithmetic: with P ≈ 1e-2 and an autocorrelation time of a few samples, an honest error of
# 5 % of P (what a ±20 % equivalence needs with both points' errors) takes ~10⁵–10⁶ effectively
# independent samples per point: the `paper` profile (512 × 10⁴ turnover times). `local` (4 ×
# 1000 turnover times per point, ~47 min of CPU by `runner plan`, `fine` two thirds of it; about
# 40 knotting events per point, as fig1) and `quick` (2 × 100, a few minutes) give P per preset
# with its honest error, far from the ±20 % that equivalence needs.
name: convergence
title: "Knot probability across accuracy presets (λ = 6, Γ = 1e-3, L7)"
description: >
  Each accuracy preset (draft, standard, fine) at St = 1e-2. Equivalence against `fine` is judged by runner
  converge with a margin of ±20 % of P.
default_profile: local
scene:
  flow: L7
  length: 6
  rigidity: 1.0e-3
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
run:
  duration: 2000
  transient: 10
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: false
sweep:
  accuracy: [draft, standard, fine]
profiles:
  paper:
    run:
      duration: 10000
      realizations: 512
  local:
    run:
      duration: 1000
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 50

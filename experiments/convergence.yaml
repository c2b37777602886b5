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
  # Sized for the ±20 % equivalence test with 80 % power where two presets agree: the 90 %
  # interval of the difference must fit within ±0.2 P_ref, so σ_diff ≤ 0.2 P_ref / (1.645 +
  # 1.28) = 2.0e-3 at P ≈ 0.029. `local` measured σ_P ≈ 0.015 per 4000 turnover times (σ² T ≈
  # 0.9), so each preset needs T = 2 × 0.9 / σ_diff² ≈ 4.5e5 turnover times: 128 × 4000. CPU at
  # `local`'s measured cost (0.065, 0.11 and 0.34 s per turnover time): ~9, 16 and 48 h, ~73 h
  # in all (`runner plan`'s estimate: 4.2 days), 1–2 h as a 64-core Slurm array (`runner slurm experiments/convergence.yaml
  # --profile equivalence`), then `runner converge experiments/studies/convergence_orders.yaml
  # --profile equivalence`. A tenth of `paper`.
  equivalence:
    run:
      duration: 4000
      realizations: 128
      checkpoint_every: 500
  local:
    run:
      duration: 1000
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 50

# Paper Figure 2(b): knot probability versus fiber length λ at Γ = 1e-3, flows L7, L11, 111.
name: fig2b
title: "Knot probability versus fiber length (Γ = 1e-3)"
description: >
  Favier, Figure 2(b). The resolution grows with the length: 64 points per unit length (as
  the contact range 2 r0 requires) except in the `paper` and `target_128` profiles, which run
  the paper's 128; the paper fits (λ − λc)^δ.
default_profile: local
scene:
  stokes: 1.0e-2
  rigidity: 1.0e-3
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
  flow: [L7, L11, 111]
  length: [2, 3, 4, 6, 8]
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
      length: [1, 1.5, 2, 2.5, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
  # Eight lengths per flow, at least five above the paper's λc (1.6–2.1), so the three-parameter
  # law keeps ≥ 2 degrees of freedom; points without knots stay in the fit as upper bounds.
  # λ = 12 (a third of the cost alone) is left for the paper profile. At (λ/4)(0.03 + 0.009 λ)
  # × 1000 s of CPU per 1000 turnover times (`runner plan`, numerics-3), 3 flows × 4
  # realizations × 650 turnover times: ~1.9 h of CPU, ~58 min on 2 cores.
  local:
    run:
      duration: 650
    sweep:
      length: [1.5, 2, 3, 4, 5, 6, 8, 10]
  # The `local` sweep in the overdamped model (St = 0) at twice the step: whether the cheaper
  # model reproduces P(λ) of the paper's St = 1e-2 (issue 10). About half the CPU of `local`.
  overdamped:
    scene:
      stokes: 0
      dt: 4.0e-3
    run:
      duration: 650
    sweep:
      length: [1.5, 2, 3, 4, 5, 6, 8, 10]
  # Issue 25: flow L7 on the paper's λ grid, each point to ±15 % or to 40 000 turnover times
  # (which bounds P at the points below λc). Realizations of 1000 turnover times, over 10× the
  # longest knot lifetimes (τ ≈ 84 at λ = 12), and `extend: false`: rounds only add
  # realizations, so each finished one is final and the compact results carry the run from
  # session to session without the cache (`runner run experiments/fig2b.yaml --profile
  # target`; `runner plan` prices it).
  target:
    run:
      duration: 1000
      # The fiber starts straight: P stays near 0 for ~100 turnover times and reaches its
      # stationary level by ~300 (measured on the committed L7 runs at λ = 6–12; docs,
      # "The approach to the stationary state"), so the first 300 are not analysed. The
      # transient is not in the key: the same realizations, read from t = 300. Except the
      # longest fibers: at λ = 12, P over t = 300–500 is 0.57 [0.41, 0.75] of P over 500–1000
      # (32 realizations), flat from 500 on; at λ ≤ 10 the ratio holds 1 (docs, "λ = 12
      # relaxes more slowly"). So 300 up to λ = 10, rising to 500 at λ = 12.
      transient: 300
      transient_law: {by: length, points: [[10, 300], [12, 500]]}
      realizations: 8
      checkpoint_every: 100
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      flow: [L7]
      length: [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12]
  # `target` at the paper's 128 points per unit length (the `paper` profile's model; at 64
  # P at λ = 6 is half of it: resolution.yaml `full_at_6`), computed from numerics-7 on, in
  # the same rounds and with the same reading.
  # λ = 2.5, the lowest λ with knots, gets 4× the budget: the fit's λc is decided there. A
  # Fisher forecast at the law (λc, δ) = (2.1, 2.9) and each point's measured variance after
  # round 3 puts σ(λc) at 0.30 with every point at 40 000 and at 0.18 with 160 000 at λ = 2.5,
  # for 1.3 CPU-h more (`scripts/fit_design_forecast.py`); the reports' own fit, on synthetic
  # sweeps of this design, narrows λc's 95 % interval by a third, which still reaches its
  # bound (engine example `fit_design`; docs, "Where the turnover times decide λc").
  target_128:
    scene:
      points_per_length: 128
    run:
      duration: 1000
      transient: 300
      transient_law: {by: length, points: [[10, 300], [12, 500]]}
      realizations: 8
      checkpoint_every: 100
      target:
        relative_error: 0.15
        max_turnover_times: 40000
        extend: false
        budget_law: {by: length, points: [[2, 40000], [2.5, 160000], [3, 40000]]}
    sweep:
      flow: [L7]
      length: [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12]
  # Issue 25, after L7: flows L11 and 111 on `target`'s grid, each point to ±25 % or to
  # 16 000 turnover times, read as `target` is (the straight start's transient was measured
  # in L7 only; each report's stationarity check says whether it holds here).
  # At the paper's 128 points per unit length, as `target_128`: the grid changes P near the
  # onset (L7, λ = 4 and 6), so the flows are compared in the paper's model.
  target_other_flows:
    scene:
      points_per_length: 128
    run:
      duration: 1000
      transient: 300
      transient_law: {by: length, points: [[10, 300], [12, 500]]}
      realizations: 8
      checkpoint_every: 100
      target: {relative_error: 0.25, max_turnover_times: 16000, extend: false}
    sweep:
      flow: [L11, 111]
      length: [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12]
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 25
    sweep:
      flow: [L7]
      length: [3, 4, 6]

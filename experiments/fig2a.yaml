# Paper Figure 2(a): knot probability versus bending rigidity Γ at λ = 4, flows L7, L11, 111.
name: fig2a
title: "Knot probability versus bending rigidity (λ = 4)"
description: >
  Favier, Figure 2(a). The fiber starts straight with a random orientation and position, at
  rest, and is followed in three ABC flows for a range of Γ; the knot probability is the
  fraction of analysed conformations that are knotted. The paper fits α exp(−β Γ²).
default_profile: local
scene:
  stokes: 1.0e-2
  length: 4
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
  points_per_length: 64     # 256 points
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
  rigidity: {log: [1.0e-4, 1.0e-1], points: 7}
report:
  fits: [gamma_exponential]
  # Every Γ is fitted, as the paper's α (the plateau) implies: the law is flat below
  # Γ ≈ 1/√β ≈ 3e-3, so the small-Γ points set α and the decay sets β. (`fit_range` would fit
  # a stretch only; taking the points from P's maximum on, as the reports did until
  # 2026-12-25, let one noisy point choose the fitted ones.)
profiles:
  # The paper's scale: 10^4 turnover times, 4 samples per turnover time, 512 realizations.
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
      rigidity: {log: [1.0e-5, 1.0e-1], points: 13}
  # L7's exp(−βΓ²) falls from 1 to 1e-2 between Γ = 0 and 7e-3 (L11, 111: 1.4e-2), so the grid
  # is linear in the decay region with two plateau points below. 27 points × 4 realizations ×
  # 950 turnover times at λ = 4 (~68 s of CPU per 1000, `runner plan`, numerics-3): ~2 h of CPU,
  # ~58 min on 2 cores, the issue's budget. That is short of the ~20 knotting events per point
  # that the fit wants: at Γ = 1e-3 in L7 the rate is ~1.8e-3 events per turnover time (fig8's
  # r0 = 0.01 point, 7 events in 4000), so each L7 plateau point holds ~7 events and the decay
  # points fewer; 111 (α six times smaller) fewer still, so its fit may be refused at this
  # scale, and the report says so. Twenty events per point would take ~7 h of CPU.
  local:
    run:
      duration: 950
    sweep:
      rigidity: [1.0e-4, 1.0e-3, 2.0e-3, 3.0e-3, 4.0e-3, 5.0e-3, 6.0e-3, 8.0e-3, 1.0e-2]
  # The `local` sweep in the overdamped model (St = 0) at twice the step: whether the cheaper
  # model reproduces P(Γ) of the paper's St = 1e-2 (issue 10). About half the CPU of `local`.
  overdamped:
    scene:
      stokes: 0
      dt: 4.0e-3
    run:
      duration: 950
    sweep:
      rigidity: [1.0e-4, 1.0e-3, 2.0e-3, 3.0e-3, 4.0e-3, 5.0e-3, 6.0e-3, 8.0e-3, 1.0e-2]
  # Issue 25: flow L7 through the decay region, each point to ±15 % or to 40 000 turnover
  # times, in rounds of 1000-turnover-time realizations (`extend: false`, as fig2b `target`).
  # Its Γ = 1e-3 point is fig2b `target`'s λ = 4 point: the same settings, so the same
  # realizations (pooled, computed once). `runner plan` prices it.
  target:
    run:
      duration: 1000
      # The fiber starts straight: P stays near 0 for ~100 turnover times and reaches its
      # stationary level by ~300 (measured on the committed L7 runs at λ = 6–12; docs,
      # "The approach to the stationary state"), so the first 300 are not analysed. The
      # transient is not in the key: the same realizations, read from t = 300.
      transient: 300
      realizations: 8
      checkpoint_every: 100
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      flow: [L7]
      rigidity: [1.0e-4, 5.0e-4, 1.0e-3, 2.0e-3, 3.0e-3, 4.0e-3, 6.0e-3]
  # `target` at the paper's 128 points per unit length, from numerics-7 on (fig2b
  # `target_128`'s companion: its Γ = 1e-3 point is that profile's λ = 4 point, pooled).
  target_128:
    scene:
      points_per_length: 128
    run:
      duration: 1000
      transient: 300
      realizations: 8
      checkpoint_every: 100
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      flow: [L7]
      rigidity: [1.0e-4, 5.0e-4, 1.0e-3, 2.0e-3, 3.0e-3, 4.0e-3, 6.0e-3]
  # Issue 25, after L7: flows L11 and 111 on `target`'s grid, each point to ±25 % or to
  # 16 000 turnover times, read from t = 300 as `target` is (the straight start's transient
  # was measured in L7 only; each report's stationarity check says whether it holds here).
  # At the paper's 128 points per unit length, as `target_128`: the grid changes P near the
  # onset (L7, λ = 4 and 6), so the flows are compared in the paper's model.
  target_other_flows:
    scene:
      points_per_length: 128
    run:
      duration: 1000
      transient: 300
      realizations: 8
      checkpoint_every: 100
      target: {relative_error: 0.25, max_turnover_times: 16000, extend: false}
    sweep:
      flow: [L11, 111]
      rigidity: [1.0e-4, 5.0e-4, 1.0e-3, 2.0e-3, 3.0e-3, 4.0e-3, 6.0e-3]
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 25
    sweep:
      rigidity: {log: [1.0e-3, 1.0e-1], points: 3}

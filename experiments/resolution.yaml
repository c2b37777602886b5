# Issue 25, item 2: does the knot probability depend on the grid resolution? The paper's contact
# force acts per pair of grid points, so its stiffness per unit length grows with the points per
# unit length. The paper keeps the points per length constant and reaches N = 1536 at λ = 12:
# 128 per unit length; knotflow's default is 64, the least the contact range 2 r0 allows.
name: resolution
title: "Knot probability at 64 and 128 grid points per unit length (L7)"
description: >
  The scene of Figure 2(b) (flow L7, Γ = 1e-3, St = 1e-2, r0 = 1e-2, F0 = K = 1e3, dt = 2e-3)
  at two resolutions, 64 and 128 points per unit length. If P differs between them, the paper's
  per-pair contact law has no continuum limit and the reproduction must use the paper's 128.
default_profile: local
scene:
  flow: L7
  stokes: 1.0e-2
  rigidity: 1.0e-3
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
  length: 10
run:
  duration: 500
  transient: 10
  samples_per_time: 4
  realizations: 8
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: false
sweep:
  points_per_length: [64, 128]
profiles:
  # λ = 10, where P ≈ 0.2 and knots live ~45 turnover times: 8 × 500 turnover times per
  # resolution (runs ~10 knot lifetimes long), about ±20 %; ~1 h of CPU in all.
  local: {}
  # λ = 6 and 10 to ±15 % or 40 000 turnover times each, in rounds of 1000-turnover-time
  # realizations (`extend: false`), with fig2b's `target` analysis (`locate: true`), so that
  # the 64-point arm is the same realizations as fig2b `target`'s λ = 6 and 10 (pooled: the
  # same keys) and only the 128-point arm costs anything new. A multi-session run.
  full:
    analysis:
      locate: true
    run:
      duration: 1000
      # The fiber starts straight: P stays near 0 for ~100 turnover times and reaches its
      # stationary level by ~300 (measured on the committed L7 runs at λ = 6–12; docs,
      # "The approach to the stationary state"), so the first 300 are not analysed. The
      # transient is not in the key: the same realizations, read from t = 300.
      transient: 300
      realizations: 8
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      length: [6, 10]
  # `full` at λ = 6 alone: a profile's points go through their rounds in lockstep, so in
  # `full` the λ = 6 arms would wait for λ = 10's (twice the cost per turnover time at 128
  # points per unit length). The same realizations as `full`'s λ = 6 points.
  full_at_6:
    analysis:
      locate: true
    run:
      duration: 1000
      transient: 300
      realizations: 8
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      length: [6]
  # Is 128 converged at λ = 6, where P doubles from 64 to 128 (`full_at_6`)? 192 points per
  # unit length against 128, 40 000 turnover times each; the 128 arm is `full_at_6`'s (the
  # same keys), so only the 192 arm costs anything new (~2.3× the 128 arm per turnover time).
  converged_at_6:
    analysis:
      locate: true
    run:
      duration: 1000
      transient: 300
      realizations: 8
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      length: [6]
      points_per_length: [128, 192]
  # fig2a `target` finds P at Γ = 1e-4 (λ = 4) 2.6× below P at Γ = 1e-3: a maximum where the
  # paper has a plateau. A softer fiber bends on shorter scales, so this is where the grid
  # could matter. The same point at 64 and 128 points per unit length, 32 000 turnover times
  # each: the 64-point arm is fig2a `target`'s Γ = 1e-4 point (the same keys, computed once).
  small_rigidity:
    scene:
      length: 4
      rigidity: 1.0e-4
    analysis:
      locate: true
    run:
      duration: 1000
      transient: 300
      realizations: 8
      target: {relative_error: 0.15, max_turnover_times: 32000, extend: false}
  # Where P depends on the resolution, is it the contact law? The paper's force acts per pair
  # of grid points, so at twice the points per unit length a pressed strand feels twice the
  # force density: 64 points per unit length with F0 doubled has the contact density of 128
  # with the paper's F0 and the 64-point grid's bending. λ = 6, each to ±15 % or 40 000
  # turnover times; the F0 = 1e3 arm is fig2b `target`'s λ = 6 point (the same keys).
  contact_density:
    scene:
      length: 6
    analysis:
      locate: true
    run:
      duration: 1000
      transient: 300
      realizations: 8
      target: {relative_error: 0.15, max_turnover_times: 40000, extend: false}
    sweep:
      points_per_length: [64]
      contact_force: [1.0e+3, 2.0e+3]
  quick:
    run:
      duration: 40
      realizations: 2
      checkpoint_every: 20

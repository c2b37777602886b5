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
profiles:
  # The paper's scale: 10^4 turnover times, 4 samples per turnover time, 512 realizations.
  paper:
    run:
      duration: 10000
      transient: 0
      realizations: 512
      checkpoint_every: 500
    sweep:
      rigidity: {log: [1.0e-5, 1.0e-1], points: 13}
  # Under an hour on this 2-core machine by the cost model (the base values).
  local: {}
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 25
    sweep:
      rigidity: {log: [1.0e-3, 1.0e-1], points: 3}

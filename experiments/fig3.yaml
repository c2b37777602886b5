# Paper Figure 3: knot types. (a) example conformations of the types seen at λ = 6; (b) the
# fraction of knots with each crossing number versus λ; (c) the types within a crossing number at
# λ = 10, with their unknotting numbers (inset: by unknotting number). Γ = 1e-3, flow L7.
name: fig3
title: "Knot types versus fiber length (Γ = 1e-3, flow L7)"
description: >
  Favier, Figure 3. The paper classified knots by their Alexander polynomial alone (KymoKnot);
  we identify them by Alexander, Jones and HOMFLY-PT with chirality, and give both
  classifications side by side.
default_profile: local
scene:
  flow: L7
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
  snapshots: 8
sweep:
  length: [4, 6, 8, 10, 12]
report:
  panels: [knot_examples]   # (a): one conformation per knot type at λ = 6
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
      length: [3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
  # Costed by `runner plan` (numerics-3): ~(68 + 126 + 210 + 306 + 420) s of CPU per realization
  # per 1000 turnover times; at 800 and 4 realizations, ~60 min of CPU, ~30 min on 2 cores.
  # Knots are frequent at λ ≥ 6, so types are counted in the hundreds of samples.
  local:
    run:
      duration: 800
  quick:
    run:
      duration: 100
      realizations: 1
      checkpoint_every: 25
    sweep:
      length: [6, 10]

# Paper Figure 6: (a) PDF of the knot size (arc length of the shortest knotted portion) for
# several λ at Γ = 1e-3, flow L7; (b) a tight-knot transition, three conformations about 10
# turnover times apart. The ideal trefoil's ropelength, 16.372, is in tube diameters; the tube
# diameter is 2 r0 here (contact acts below 2 r0), so the bound is 16.372 × 2 r0 (the paper's
# caption writes 16.372 r0).
name: fig6
title: "Knot sizes for several fiber lengths, and a tight-knot transition (Γ = 1e-3)"
description: >
  Favier, the figure on tight knots: knots are located on the open chain (analysis.locate)
  and their sizes collected over all knotted conformations (6a); each realization keeps three
  frames 10 turnover times apart that end at its smallest framed knot, and the report draws
  the tightest of them at λ = 6 (6b).
default_profile: local
scene:
  flow: L7
  stokes: 1.0e-2
  rigidity: 1.0e-3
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
  snapshots: 8
  # Fig. 6b: a frame every 10 turnover times; each record keeps the three successive frames
  # that end at its smallest located knot.
  transition_interval: 10
report:
  panels: [tight_transition]
sweep:
  length: [4, 6, 8]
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
      length: [4, 6, 8, 10, 12]
  # Σλ = 18 × 4 × 2000 turnover times: ~29 min of CPU, ~14 min on 2 cores.
  local: {}
  quick:
    run:
      duration: 100
      realizations: 2
      checkpoint_every: 25
    sweep:
      length: [6]

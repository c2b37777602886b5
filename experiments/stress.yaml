# Long-run stress benchmark (issue 8): the paper's Fig. 2b physics in dense contact at the
# default numerics. `runner status experiments/stress.yaml` lists completed, recovered and failed
# realizations; the report's numerical-health table gives the worst length and stretch errors, the minimum
# contact distance and the cost per turnover time.
name: stress
title: "Long runs in dense contact: failures, recoveries and errors at the default numerics"
description: >
  Flow L7, Γ = 1e-3, St = 1e-2, r0 = 1e-2, F0 = 1e3, K = 1e3, 64 points per unit length,
  dt = 2e-3, BDF2. Without a failure, 48 000 turnover times bound the failure rate below
  6e-5 per turnover time at 95 % (−ln 0.05 / 48 000).
default_profile: full
scene:
  flow: L7
  stokes: 1.0e-2
  rigidity: 1.0e-3
  radius: 1.0e-2
  contact_force: 1.0e+3
  penalty: 1.0e+3
  points_per_length: 64
run:
  duration: 3000
  transient: 5
  samples_per_time: 4
  realizations: 4
  checkpoint_every: 100
analysis:
  closure: minimally_interfering
  locate: false
sweep:
  length: [6, 8, 10, 12]
profiles:
  full: {}
  local:
    run:
      duration: 400
      realizations: 2
      checkpoint_every: 50
  long:
    run:
      duration: 1000
      realizations: 2
      checkpoint_every: 100
  quick:
    run:
      duration: 50
      realizations: 1
      checkpoint_every: 25

# The quickstart's fiber (L7, Γ = 1e-3, N = 64 λ, contact on) at λ = 6 and 8 with a precision
# target instead of a count (issue 24, item 3): realizations are added, or extended while they
# are short against the knot lifetimes, until P's 95 % interval is within ±30 % or the point
# has spent 1200 turnover times. By the cost model (0.13 and 0.20 s per turnover time at λ = 6
# and 8) at most ~6.6 min of CPU; `runner plan` estimates it from the cache once a round is in.
name: quickstart_target
title: "Quickstart with a precision target: P within ±30 % at λ = 6 and 8"
description: >
  The quickstart's configuration with `run.target`: each point is sized in rounds decided on
  prefixes of its realizations, so the realizations and P are the same for any `-j`.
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
  duration: 100              # the first round: 2 realizations of 100 turnover times
  transient: 10
  samples_per_time: 4
  realizations: 2
  checkpoint_every: 50
  target: {relative_error: 0.3, max_turnover_times: 1200}
analysis:
  closure: minimally_interfering
  locate: true
sweep:
  length: [6, 8]
report:
  fits: []
profiles:
  local: {}
  quick:
    run:
      duration: 20
      target: {relative_error: 0.3, max_turnover_times: 80}

# Issue 10, trajectory part: `runner converge experiments/studies/convergence_orders.yaml` (a few
# minutes on one core). Every setting integrates the same random straight start (seed 3) in
# L7 for `horizon` turnover times and is compared with its study's reference at the two free
# ends. Contact is off in the order studies (their refinements are then not limited by the
# contact resolution rule, and a contact event would mix a non-smooth force into the orders);
# the presets study has contact on, at the paper's r0 = 1e-2 and F0 = 1e3.
# Not a manifest (it lives outside experiments/*.yaml for that reason). The knot probability
# part reads the realizations of experiments/convergence.yaml and convergence_overdamped.yaml from the
# cache (`runner run experiments/convergence.yaml --profile quick|local|paper` first).
name: convergence_orders
title: "Convergence study: trajectory error, observed orders and cost of the numerical settings"
description: >
  Flow L7, λ = 4, Γ = 1e-3, St = 1e-2 (0 where stated), K = 1e3 except where the penalty rate
  is held fixed. Space studies run at dt = 6.25e-5 (BDF2, time error ~3e-8), so that the time error
  stays below the spatial one; time studies at 64 points per unit length and FD order 6, with K = 62.5 so
  that the effective penalty rate min(K, 1/(2 dt)) is 62.5 at every dt.
horizon: 2
scene:
  flow: L7
  length: 4
  rigidity: 1.0e-3
  stokes: 1.0e-2
  contact_force: off
  seed: 3
studies:
  - name: space, FD order 6
    scene: {dt: 6.25e-5, fd_order: 6}
    vary: points_per_length
    values: [48, 64, 96, 128, 192, 256]
    reference: 256
  - name: space, FD order 4
    scene: {dt: 6.25e-5, fd_order: 4}
    vary: points_per_length
    values: [48, 64, 96, 128, 192]
    reference_scene: {points_per_length: 256, fd_order: 6}
  - name: space, FD order 2
    scene: {dt: 6.25e-5, fd_order: 2}
    vary: points_per_length
    values: [48, 64, 96, 128, 192]
    reference_scene: {points_per_length: 256, fd_order: 6}
  - name: time, BDF1
    scene: {bdf_order: 1, penalty: 62.5}
    vary: dt
    values: [8.0e-3, 4.0e-3, 2.0e-3, 1.0e-3, 5.0e-4]
    reference_scene: {dt: 6.25e-5, bdf_order: 2}
  - name: time, BDF2
    scene: {bdf_order: 2, penalty: 62.5}
    vary: dt
    values: [8.0e-3, 4.0e-3, 2.0e-3, 1.0e-3, 5.0e-4]
    reference_scene: {dt: 6.25e-5, bdf_order: 2}
  - name: time, BDF3 at St = 0
    description: "BDF3 is refused below dt = St/6 with St > 0; at St = 0 it has no window."
    scene: {bdf_order: 3, penalty: 62.5, stokes: 0}
    vary: dt
    values: [8.0e-3, 4.0e-3, 2.0e-3, 1.0e-3, 5.0e-4]
    reference_scene: {dt: 6.25e-5, bdf_order: 3}
  - name: time, BDF2 at St = 0
    description: "The overdamped model at the same steps, against its own reference: how far dt can grow."
    scene: {bdf_order: 2, penalty: 62.5, stokes: 0}
    vary: dt
    values: [1.6e-2, 8.0e-3, 4.0e-3, 2.0e-3, 1.0e-3, 5.0e-4]
    reference_scene: {dt: 6.25e-5, bdf_order: 3}
  - name: presets, contact on
    description: "The accuracy presets at the paper's contact settings, K = 1e3 (each preset's own penalty rate). The reference: 192 points per unit length, dt = 2.5e-4."
    scene: {contact_force: 1.0e+3, radius: 1.0e-2}
    vary: accuracy
    values: [draft, standard, fine]
    reference_scene: {accuracy: fine, points_per_length: 192, dt: 2.5e-4}
probability:
  manifests: [../convergence.yaml, ../convergence_overdamped.yaml]
  profile: local
  reference: {accuracy: fine}
  margin: 0.2

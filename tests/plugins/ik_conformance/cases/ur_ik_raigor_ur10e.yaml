# ur_ik on the Raigor ur10e: an analytic solver, every branch returned.
manifest: robots/raigor_ur10e/manifest.yaml   # relative to the source tree
instance: ik
analytic: true                # the original configuration must be among the solutions
cases: 20000
seed: 1
seed_perturbation: 0.0        # rad; analytic solvers get no seed in the round trip
position_tolerance: 1.0e-10   # m
orientation_tolerance: 1.0e-10  # rad
min_success_rate: 0.9999

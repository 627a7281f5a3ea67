# dls_ik on the Raigor ur5e: an iterative solver seeded within 0.1 rad of the answer.
manifest: robots/raigor_ur5e/manifest.yaml
instance: iterative_ik
analytic: false
cases: 20000
seed: 2
seed_perturbation: 0.1
position_tolerance: 1.0e-9
orientation_tolerance: 1.0e-9
min_success_rate: 0.999

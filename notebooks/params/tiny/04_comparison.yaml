sizes: [5, 8]
methods: [robotsp, robotsp_plus, gtsp_lkh, gtsp_pyvrp, exact]
exact_max_targets: 5
lkh_trials: [20]
pyvrp_iterations: [200]
plan_time: 1.0
n_jobs: 1
anytime_sizes: [8]
anytime_time_limit: 1.0

sizes: [8, 25, 50]
exact_max_targets: 8
lkh_trials: [100]
pyvrp_iterations: [1000]
anytime_sizes: [25]
anytime_time_limit: 5.0

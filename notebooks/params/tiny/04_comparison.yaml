# tests/test_notebooks.py: the UR5's cell (a fifth of the paper cell's Step 3 work); work budgets but for the
# anytime curves, time-based by nature
sizes: [5, 8]
robot: ur5
methods: [robotsp, robotsp_plus, gtsp_lkh, gtsp_pyvrp, exact]
exact_max_targets: 5
lkh_trials: [20]
pyvrp_iterations: [200]
n_jobs: 1
anytime_sizes: [8]
anytime_time_limit: 0.5

# tests/test_notebooks.py: the UR5's cell (a fifth of the paper cell's Step 3 work); the work budgets only
sizes: [5, 8]
robot: ur5
n_jobs: 1
seed_sizes: [5]
planner_seeds: [0, 1]

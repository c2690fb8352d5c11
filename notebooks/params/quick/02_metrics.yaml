sizes: [10, 25, 50]
seed_sizes: [25]
planner_seeds: [0, 1, 2]

sizes: [25, 50]
planner_seeds: [0, 1, 2]

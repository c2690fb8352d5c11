sizes: [5, 8]
plan_time: 1.0
n_jobs: 1

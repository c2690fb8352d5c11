sizes: [5, 8]
divisors: [1, 4]
plan_time: 1.0
n_jobs: 1

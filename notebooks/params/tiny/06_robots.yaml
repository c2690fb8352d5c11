# tests/test_notebooks.py: the work budgets only
robots: [ur5, panda]
divisors: [1, 4]
n: 8
n_jobs: 1

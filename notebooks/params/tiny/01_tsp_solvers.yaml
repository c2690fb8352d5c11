# tests/test_notebooks.py: the smallest run that still draws every line; no time limit (5 and 8 holes)
sizes: [5, 8]
time_limit: null
n_jobs: 1

# tests/test_notebooks.py: the smallest run that still draws every line
sizes: [5, 8]
time_limit: 10.0
n_jobs: 1

tour_n: 8
graph_targets: 3

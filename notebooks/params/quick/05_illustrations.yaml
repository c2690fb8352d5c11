tour_n: 50

# make figures QUICK=1: small sizes, same plots, written under build/quick/
sizes: [10, 25, 50]
time_limit: 20.0

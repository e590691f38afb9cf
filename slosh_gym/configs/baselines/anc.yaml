# ANC gains (agents.nutation) for SloshGym/SpinNutation-v0, the sloshing vehicle: the least propellant of
# the search on tuning seeds 0..7 that keeps the nutation below 0.5 deg after the first 60 s in every
# episode (61.4 g mean, peak 0.261 deg; 18 candidates, none failed):
#   python benchmarks/tune_baselines.py spin --seeds 8
# It sits on the grid's edge (widest window, lowest on-threshold and off-threshold searched): the
# sloshing vehicle's nutation grows in proportion to itself, so holding it low costs less.
name: anc
anc_window_deg: 45.0
anc_on_deg: 0.25
anc_off_deg: 0.1

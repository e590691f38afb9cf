# ANC gains (agents.baselines.nutation) for SloshGym/SpinNutation-v0, the sloshing vehicle: the least propellant of
# the search on tuning seeds 0..7 that keeps the nutation below 0.5 deg after the first 60 s in every
# episode (52.2 g mean, peak 0.157 deg; 36 candidates, the 9 with a 10 deg window failed: too slow a capture):
#   python benchmarks/tune_baselines.py spin --seeds 8
# Its thresholds are the lowest searched: the sloshing vehicle's nutation grows in proportion to itself, so
# holding it lower costs less (on 0.25 / off 0.05 deg: 55.3 g; on 0.45 / off 0.05: 59.2 g, same window).
name: anc
anc_window_deg: 20.0
anc_on_deg: 0.15
anc_off_deg: 0.05

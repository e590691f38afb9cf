# ANC gains (agents.nutation) for the rigid reference of SloshGym/SpinNutation-v0 (slosh: false): the least
# propellant of the search on tuning seeds 0..7 with the nutation below 0.5 deg after the first 60 s
# (34.7 g mean, peak 0.200 deg; 18 candidates, none failed; the on-threshold does not matter, a captured
# rigid vehicle never fires again):
#   python benchmarks/tune_baselines.py spin --seeds 8 --rigid
# On the grid's edge too (narrowest window, highest off-threshold searched): stopping early and firing
# only near b2 spends least.
name: anc_rigid
anc_window_deg: 20.0
anc_on_deg: 0.25
anc_off_deg: 0.2

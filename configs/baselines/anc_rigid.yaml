# ANC gains (agents.baselines.nutation) for the rigid reference of SloshGym/SpinNutation-v0 (slosh: false): the least
# propellant of the search on tuning seeds 0..7 with the nutation below 0.5 deg after the first 60 s
# (30.5 g mean, peak 0.399 deg; 36 candidates, none failed):
#   python benchmarks/tune_baselines.py spin --seeds 8 --rigid
# A captured rigid vehicle never fires again, so the search stops the capture as early as the 0.5 deg
# bound allows (the highest off-threshold searched) with the narrowest window (firing only near b2).
name: anc_rigid
anc_window_deg: 10.0
anc_on_deg: 0.45
anc_off_deg: 0.4

# ANC gains (agents.baselines.nutation) for SloshGym/SpinNutation-v0's sloshing vehicle with a MEMS-class rate gyro's
# errors (task spin_nutation_gyro: 0.05 deg/s white noise per 20 ms sample, bias walk 5e-4 deg/s/sqrt(s)): the
# least propellant of the search on tuning seeds 0..7 that keeps the nutation below 0.5 deg after the first 60 s
# in every episode (51.95 g mean, peak 0.082 deg; 36 candidates, the 9 with a 10 deg window failed):
#   python benchmarks/tune_baselines.py spin_gyro --seeds 8
# The shipped `anc` (off at 0.05 deg) sits at the estimate's noise floor (~0.054 deg at 60 rpm) and keeps firing
# on noise (57.5 g on the same seeds); an off-threshold of 0.1 deg lets the deadband open again.
name: anc_gyro
anc_window_deg: 20.0
anc_on_deg: 0.15
anc_off_deg: 0.1

# Active nutation control (agents.nutation) for SloshGym/SpinNutation-v0: placeholder defaults, replaced by
# the tuned values below
name: anc
anc_window_deg: 30.0
anc_on_deg: 0.3
anc_off_deg: 0.1

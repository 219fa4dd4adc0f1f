# Cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-12:
# pure-cement cylinder 0.05:0.1 m, lattice spacing 0.0033 m, strain rate 1 1/s,
# target UCS 85e6 Pa ± 1e6 Pa (runs: iterations.csv).
CEMENT_SC := 0.00123253

# rock critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# rock cylinder 0.05:0.1 m, lattice spacing 0.0022 m, horizon 0.01 m, strain rate 1 1/s,
# surface correction none,
# target UCS 150e6 Pa ± 1e6 Pa; reached UCS 149790303.4 Pa, E 5.444124901e+10 Pa (runs: rock-h0.0022-d0.01-r1-s0.05x0.1-lattice-none.csv).
ROCK_SC := 0.00081407
ROCK_SC_KEY := h0.0022-d0.01-r1-s0.05x0.1-lattice-none
ROCK_SC_UCS := 149790303.4
ROCK_SC_E := 5.444124901e+10

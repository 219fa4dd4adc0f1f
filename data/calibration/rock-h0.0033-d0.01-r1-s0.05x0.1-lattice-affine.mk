# rock critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# rock cylinder 0.05:0.1 m, lattice spacing 0.0033 m, horizon 0.01 m, strain rate 1 1/s,
# surface correction affine,
# target UCS 150e6 Pa ± 1e6 Pa; reached UCS 149299435.5 Pa, E 5.51395206e+10 Pa (runs: rock-h0.0033-d0.01-r1-s0.05x0.1-lattice-affine.csv).
ROCK_SC := 0.000777423
ROCK_SC_KEY := h0.0033-d0.01-r1-s0.05x0.1-lattice-affine
ROCK_SC_UCS := 149299435.5
ROCK_SC_E := 5.51395206e+10

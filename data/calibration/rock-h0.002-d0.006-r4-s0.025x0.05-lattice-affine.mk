# rock critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# rock cylinder 0.025:0.05 m, lattice spacing 0.002 m, horizon 0.006 m, strain rate 4 1/s,
# surface correction affine,
# target UCS 150e6 Pa ± 1e6 Pa; reached UCS 149740550.9 Pa, E 5.405859847e+10 Pa (runs: rock-h0.002-d0.006-r4-s0.025x0.05-lattice-affine.csv).
ROCK_SC := 0.000789333
ROCK_SC_KEY := h0.002-d0.006-r4-s0.025x0.05-lattice-affine
ROCK_SC_UCS := 149740550.9
ROCK_SC_E := 5.405859847e+10

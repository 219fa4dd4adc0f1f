# cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# cement cylinder 0.025:0.05 m, lattice spacing 0.002 m, horizon 0.006 m, strain rate 4 1/s,
# surface correction affine,
# target UCS 85e6 Pa ± 1e6 Pa; reached UCS 84989653.19 Pa, E 1.96426787e+10 Pa (runs: cement-h0.002-d0.006-r4-s0.025x0.05-lattice-affine.csv).
CEMENT_SC := 0.00122858
CEMENT_SC_KEY := h0.002-d0.006-r4-s0.025x0.05-lattice-affine
CEMENT_SC_UCS := 84989653.19
CEMENT_SC_E := 1.96426787e+10

# cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# cement cylinder 0.05:0.1 m, lattice spacing 0.0033 m, horizon 0.01 m, strain rate 1 1/s,
# surface correction affine,
# target UCS 85e6 Pa ± 1e6 Pa; reached UCS 85933194.44 Pa, E 2.003505119e+10 Pa (runs: cement-h0.0033-d0.01-r1-s0.05x0.1-lattice-affine.csv).
CEMENT_SC := 0.00121345
CEMENT_SC_KEY := h0.0033-d0.01-r1-s0.05x0.1-lattice-affine
CEMENT_SC_UCS := 85933194.44
CEMENT_SC_E := 2.003505119e+10

# cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# cement cylinder 0.025:0.05 m, lattice spacing 0.002 m, horizon 0.006 m, strain rate 2 1/s,
# surface correction affine,
# target UCS 85e6 Pa ± 1e6 Pa; reached UCS 85015163.09 Pa, E 1.964267769e+10 Pa (runs: cement-h0.002-d0.006-r2-s0.025x0.05-lattice-affine.csv).
CEMENT_SC := 0.00121639
CEMENT_SC_KEY := h0.002-d0.006-r2-s0.025x0.05-lattice-affine
CEMENT_SC_UCS := 85015163.09
CEMENT_SC_E := 1.964267769e+10

# cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-23:
# cement cylinder 0.025:0.05 m, lattice spacing 0.002 m, horizon 0.006 m, strain rate 2 1/s,
# target UCS 85e6 Pa ± 1e6 Pa; reached UCS 85758256.36 Pa, E 2.143590336e+10 Pa (runs: cement-h0.002-d0.006-r2-s0.025x0.05-lattice-none.csv).
# surface correction none (plain LPS; made before the key named the model, 2026-12-24).
CEMENT_SC := 0.00122322
CEMENT_SC_KEY := h0.002-d0.006-r2-s0.025x0.05-lattice-none
CEMENT_SC_UCS := 85758256.36
CEMENT_SC_E := 2.143590336e+10

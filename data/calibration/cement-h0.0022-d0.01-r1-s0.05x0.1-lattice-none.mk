# cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-24:
# cement cylinder 0.05:0.1 m, lattice spacing 0.0022 m, horizon 0.01 m, strain rate 1 1/s,
# surface correction none,
# target UCS 85e6 Pa ± 1e6 Pa; reached UCS 85021493.47 Pa, E 1.977863933e+10 Pa (runs: cement-h0.0022-d0.01-r1-s0.05x0.1-lattice-none.csv).
CEMENT_SC := 0.0012707
CEMENT_SC_KEY := h0.0022-d0.01-r1-s0.05x0.1-lattice-none
CEMENT_SC_UCS := 85021493.47
CEMENT_SC_E := 1.977863933e+10

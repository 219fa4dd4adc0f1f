# cement critical stretch calibrated by pipelines/calibrate.sh on 2026-12-23:
# cement cylinder 0.05:0.1 m, lattice spacing 0.00165 m, horizon 0.005 m, strain rate 1 1/s,
# target UCS 85e6 Pa ± 1e6 Pa; reached UCS 85188779.82 Pa, E 2.111741837e+10 Pa (runs: cement-h0.00165-d0.005-r1-s0.05x0.1-lattice-none.csv).
# surface correction none (plain LPS; made before the key named the model, 2026-12-24).
CEMENT_SC := 1.245e-3
CEMENT_SC_KEY := h0.00165-d0.005-r1-s0.05x0.1-lattice-none
CEMENT_SC_UCS := 85188779.82
CEMENT_SC_E := 2.111741837e+10

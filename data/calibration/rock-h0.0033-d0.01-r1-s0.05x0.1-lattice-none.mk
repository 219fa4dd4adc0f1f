# rock critical stretch calibrated by pipelines/calibrate.sh on 2026-12-23:
# rock cylinder 0.05:0.1 m, lattice spacing 0.0033 m, horizon 0.01 m, strain rate 1 1/s,
# target UCS 150e6 Pa ± 1e6 Pa; reached UCS 149234510.8 Pa, E 5.942538994e+10 Pa (runs: rock-h0.0033-d0.01-r1-s0.05x0.1-lattice-none.csv).
# surface correction none (plain LPS; made before the key named the model, 2026-12-24).
ROCK_SC := 0.000789028
ROCK_SC_KEY := h0.0033-d0.01-r1-s0.05x0.1-lattice-none
ROCK_SC_UCS := 149234510.8
ROCK_SC_E := 5.942538994e+10

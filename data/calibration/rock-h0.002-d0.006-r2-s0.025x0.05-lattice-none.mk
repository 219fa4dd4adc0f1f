# rock critical stretch calibrated by pipelines/calibrate.sh on 2026-12-23:
# rock cylinder 0.025:0.05 m, lattice spacing 0.002 m, horizon 0.006 m, strain rate 2 1/s,
# target UCS 150e6 Pa ± 1e6 Pa; reached UCS 149538115.8 Pa, E 5.899165459e+10 Pa (runs: rock-h0.002-d0.006-r2-s0.025x0.05-lattice-none.csv).
# surface correction none (plain LPS; made before the key named the model, 2026-12-24).
ROCK_SC := 0.00078992
ROCK_SC_KEY := h0.002-d0.006-r2-s0.025x0.05-lattice-none
ROCK_SC_UCS := 149538115.8
ROCK_SC_E := 5.899165459e+10

// Brazilian disc of pure cement to failure (issue #23 item 1, check 2): a valid indirect tensile
// test splits the disc along its loaded diameter from a crack that starts at the centre, not
// at the platens (ISRM 1978, "Suggested methods for determining tensile strength of rock
// materials", Part 2; ASTM D3967 §10: a test is valid when the fracture runs along the loaded
// diameter). The strength itself is measured and printed, not asserted (docs/validation.md §8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

// The pipelines' disc: D 50 × t 25 mm on the pipelines' lattice (h 3.3 mm, δ 10 mm), the
// cement's s_c calibrated there to the pure-cement cylinder's UCS of 85 MPa (data/calibration:
// cement-h0.0033-d0.01-r1-s0.05x0.1-lattice-affine, 85.93 MPa), affine-corrected LPS, rigid
// platens with the default μ 0.5, ε̇ 1/s of D as the pipelines load.
TEST(BrazilianFailure, SplitsAlongTheLoadedDiameterFromTheCentre) {
  test::ScopedThreads threads(1);
  const double D = 0.05, t = 0.025, h = 0.0033, R = 0.5 * D;
  const double ucs = 85.93e6;  // the calibration's pure-cement cylinder
  pd::Model model = test::disc_sample(D, t, h, test::cement(0.01, 1.21345e-3));
  pd::SolverOptions opt;
  opt.surface_correction = pd::SurfaceCorrection::affine;
  pd::Simulation sim(model, opt);
  pd::RigidPlatenOptions po = pd::rigid_platen_options(*model.sample);
  po.strain_rate = 1.0;
  auto platens = std::make_shared<pd::RigidPlatens>(sim, po);
  pd::UniaxialOptions uo;
  uo.max_strain = 0.02;
  uo.stop_after_peak = 0.7;
  uo.history_every = 20;
  pd::UniaxialTest test(sim, platens, uo);
  // The damage at the history row of the highest stress: the crack as the peak load sees it.
  double best = -1;
  std::vector<double> at_peak;
  const pd::StopReason why = test.run([&](const pd::Measurement& m) {
    if (m.stress > best) best = m.stress, at_peak = sim.to_input_order(sim.damage(), 1);
    return true;
  });
  const std::vector<double> at_end = sim.to_input_order(sim.damage(), 1);
  // Mean φ of the points near the centre and near the two contacts (|y| < D/6, within D/6 of
  // the centre or of the disc's top or bottom), and where the broken points lie at the end.
  const std::vector<double>& x = model.points.x;
  double centre = 0, contact = 0, nc = 0, nk = 0, split = 0, broken = 0;
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    const double y = x[3 * i + 1], z = x[3 * i + 2] - R;
    if (std::abs(y) < D / 6 && std::abs(z) < D / 6) centre += at_peak[i], nc += 1;
    if (std::abs(y) < D / 6 && std::abs(z) > R - D / 6) contact += at_peak[i], nk += 1;
    if (at_end[i] > 0.5) broken += 1, split += std::abs(y) < D / 5;
  }
  centre /= nc, contact /= nk;
  const double sigma_t = test.state().peak_stress;  // 2P/(π D t): pd::loaded_area of the disc
  std::printf("Brazilian pure-cement disc (h %.3g mm, %zu points): σ_t = %.4g MPa at platen strain %.3e, σ_t/σ_c = "
              "%.3f (1/%.2f; σ_c %.4g MPa); mean φ at the peak: centre %.3f, contacts %.3f; at the end %.0f points "
              "with φ > 0.5, %.0f %% within D/5 of the loaded diameter; %llu steps (%s)\n",
              1e3 * h, model.points.size(), 1e-6 * sigma_t, test.state().peak_strain, sigma_t / ucs, ucs / sigma_t,
              1e-6 * ucs, centre, contact, broken, 100 * split / broken,
              static_cast<unsigned long long>(sim.state().step), pd::to_string(why));
  EXPECT_EQ(why, pd::StopReason::post_peak);
  // The crack starts at the centre: at the peak the centre is damaged and more than the
  // contacts (a crushed contact would fail the disc there first and read a lower σ_t).
  EXPECT_GT(centre, 0.01);
  EXPECT_GT(centre, 2 * contact);
  // The split: most broken points lie along the loaded diameter.
  EXPECT_GT(broken, 20);
  EXPECT_GT(split, 0.8 * broken);
}

}  // namespace

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/curve_analysis.hpp"
#include "test_support.hpp"

namespace {

// The analysis is a few sums over at most a few hundred rows: its rounding error is of order
// 1e−14 relative, so 1e−9 checks the closed forms with a wide margin and still fails for any
// wrong point in the window (one point more or less moves the slope by > 1e−4).
constexpr double kRel = 1e-9;

/// Message of the InputError that `f` throws ("" if none).
/// Linear rise σ = E0 ε to the peak at row `peak`, then a linear drop to half the peak.
void linear_curve(double E0, double h, int peak, int after, std::vector<double>& eps,
                  std::vector<double>& sig) {
  eps.clear();
  sig.clear();
  const double sc = E0 * (peak * h);
  for (int k = 0; k <= peak; ++k) {
    eps.push_back(k * h);
    sig.push_back(E0 * (k * h));
  }
  for (int k = 1; k <= after; ++k) {
    eps.push_back((peak + k) * h);
    sig.push_back(sc * (1.0 - 0.5 * k / after));
  }
}

}  // namespace

TEST(CurveAnalysis, LinearRiseRecoversUcsAndModulus) {
  // σ = E0 ε up to ε_p = 400 h, σ_c = E0 ε_p = 80 MPa, then a drop to σ_c/2.
  const double E0 = 20e9, h = 1e-5;
  std::vector<double> eps, sig;
  linear_curve(E0, h, 400, 50, eps, sig);
  const auto a = pd::analyse_curve(eps, sig);
  const double sc = E0 * (400 * h);
  EXPECT_NEAR(a.ucs, sc, kRel * sc);
  EXPECT_EQ(a.peak_index, 400u);
  EXPECT_NEAR(a.strain_at_peak, 400 * h, kRel * 400 * h);
  EXPECT_NEAR(a.youngs_modulus, E0, kRel * E0);
  EXPECT_NEAR(a.intercept, 0.0, kRel * sc);
  EXPECT_NEAR(a.r_squared, 1.0, 1e-12);
  // Window 0.4–0.6 σ_c = rows 160..240, both edge rows included (they sit on the edges).
  EXPECT_EQ(a.fit_points, 81u);
  EXPECT_EQ(a.fit_first, 160u);
  EXPECT_EQ(a.fit_last, 240u);
  EXPECT_NEAR(a.window_low_stress, 0.4 * sc, kRel * sc);
  EXPECT_NEAR(a.window_high_stress, 0.6 * sc, kRel * sc);
  EXPECT_NEAR(a.final_ratio, 0.5, 1e-12);
  EXPECT_TRUE(a.post_peak_drop);
}

TEST(CurveAnalysis, QuadraticRiseMatchesClosedFormLeastSquares) {
  // σ = a ε − b ε² on ε_k = k h, peak at ε_p = a/(2b) = 500 h, σ_c = a²/(4b) = 50 MPa.
  // On a uniform grid the window's strains are symmetric about their mean x̄, so
  // cov(ε, ε²) = 2 x̄ var(ε) and the least-squares slope is exactly a − 2 b x̄ (the tangent
  // at x̄); the intercept is ȳ − slope x̄ = b x̄² − b var(ε), var = h²(n² − 1)/12.
  const double a = 20e9, h = 1e-5, eps_p = 500 * h, b = a / (2 * eps_p);
  std::vector<double> eps, sig;
  for (int k = 0; k <= 500; ++k) {
    const double e = k * h;
    eps.push_back(e);
    sig.push_back(a * e - b * e * e);
  }
  for (int k = 1; k <= 40; ++k) {
    eps.push_back((500 + k) * h);
    sig.push_back(a * a / (4 * b) * (1.0 - 0.02 * k));
  }
  const auto r = pd::analyse_curve(eps, sig);
  const double sc = a * a / (4 * b);
  EXPECT_NEAR(r.ucs, sc, kRel * sc);
  EXPECT_EQ(r.peak_index, 500u);
  // Window edges: σ(ε) = f σ_c at ε = ε_p (1 − sqrt(1 − f)): f = 0.4 → 112.70 h,
  // f = 0.6 → 183.77 h, far from grid points, so rows 113..183 (71 rows).
  const int k_lo = int(std::ceil(500 * (1 - std::sqrt(0.6)))),
            k_hi = int(std::floor(500 * (1 - std::sqrt(0.4))));
  ASSERT_EQ(k_lo, 113);
  ASSERT_EQ(k_hi, 183);
  const int n = k_hi - k_lo + 1;
  EXPECT_EQ(r.fit_points, std::size_t(n));
  EXPECT_EQ(r.fit_first, std::size_t(k_lo));
  EXPECT_EQ(r.fit_last, std::size_t(k_hi));
  const double xm = h * (k_lo + k_hi) / 2.0;
  const double var = h * h * (double(n) * n - 1) / 12.0;
  const double slope = a - 2 * b * xm;        // 14.08 GPa
  const double intercept = b * xm * xm - b * var;
  EXPECT_NEAR(r.youngs_modulus, slope, kRel * slope);
  EXPECT_NEAR(r.intercept, intercept, kRel * std::abs(intercept));
  EXPECT_GT(r.r_squared, 0.99);  // curved data: a good but not perfect line
  EXPECT_LT(r.r_squared, 1.0);
  EXPECT_NEAR(r.final_ratio, 0.2, 1e-12);
  EXPECT_TRUE(r.post_peak_drop);
}

TEST(CurveAnalysis, WindowEdgesAreIncludedAndNeighboursOutsideAreNot) {
  // σ_c = 85 MPa; edges written as 34e6 and 51e6 (0.4 and 0.6 of it, computed otherwise
  // than 0.4·85e6) are in; values 1e−9 relative outside the edges are out.
  const double sc = 85e6;
  const std::vector<double> sig{0, 34e6 * (1 - 1e-9), 34e6, 42.5e6, 51e6, 51e6 * (1 + 1e-9), sc,
                                0.6 * sc};
  const std::vector<double> eps{0, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3};
  const auto a = pd::analyse_curve(eps, sig);
  EXPECT_EQ(a.fit_points, 3u);
  EXPECT_EQ(a.fit_first, 2u);
  EXPECT_EQ(a.fit_last, 4u);
  // Rows 2..4 lie on σ = 8.5e9 ε + 17e6.
  EXPECT_NEAR(a.youngs_modulus, 8.5e9, kRel * 8.5e9);
  EXPECT_NEAR(a.intercept, 17e6, kRel * 17e6);
  EXPECT_NEAR(a.final_ratio, 0.6, 1e-15);
  EXPECT_TRUE(a.post_peak_drop);  // the last row, 0.6 σ_c, is below 0.9 σ_c
}

// A pre-peak load drop back into the window (micro-cracking before the peak, as slow-rate
// CGM runs show): the rows after the curve first rose above the window are on a damaged
// branch and would flatten the slope; the first passage alone gives the elastic slope.
TEST(CurveAnalysis, ModulusFromTheFirstPassageThroughTheWindow) {
  const double E0 = 10e9;
  std::vector<double> eps, sig;
  for (int k = 0; k <= 8; ++k) eps.push_back(1e-5 * k), sig.push_back(E0 * 1e-5 * k);  // up to 0.8 MPa
  // drop to 0.5 MPa (in the window 0.4–0.6 of σ_c = 1 MPa), then on to the peak and down
  for (double s : {0.5e6, 0.55e6, 0.58e6, 0.8e6, 1.0e6, 0.6e6}) eps.push_back(eps.back() + 1e-5), sig.push_back(s);
  const auto a = pd::analyse_curve(eps, sig);
  EXPECT_DOUBLE_EQ(a.ucs, 1.0e6);
  EXPECT_EQ(a.fit_first, 4u);  // 0.4 MPa
  EXPECT_EQ(a.fit_last, 6u);   // 0.6 MPa; the re-entries at rows 9–11 are out
  EXPECT_EQ(a.fit_points, 3u);
  EXPECT_NEAR(a.youngs_modulus, E0, kRel * E0);
}

TEST(CurveAnalysis, OptionsMoveTheWindowAndTheDropThreshold) {
  const double E0 = 20e9, h = 1e-5;
  std::vector<double> eps, sig;
  linear_curve(E0, h, 400, 50, eps, sig);
  pd::CurveOptions opt;
  opt.window_low = 0.2;
  opt.window_high = 0.8;
  opt.clear_drop = 0.4;  // the curve ends at 0.5 σ_c: not a drop to 40 %
  const auto a = pd::analyse_curve(eps, sig, opt);
  EXPECT_EQ(a.fit_first, 80u);
  EXPECT_EQ(a.fit_last, 320u);
  EXPECT_NEAR(a.youngs_modulus, E0, kRel * E0);
  EXPECT_FALSE(a.post_peak_drop);
  opt.window_low = 0.6;
  opt.window_high = 0.4;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::analyse_curve(eps, sig, opt); }), "modulus window"));
  opt = {};
  opt.clear_drop = 0;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::analyse_curve(eps, sig, opt); }), "clear-drop"));
}

TEST(CurveAnalysis, PlateauPeakTakesTheFirstRowAndIsNotAnError) {
  // The maximum is reached twice; the last row equals it: a peak, but no drop.
  const std::vector<double> eps{0, 1, 2, 3, 4, 5};
  const std::vector<double> sig{0, 40, 50, 60, 100, 100};
  const auto a = pd::analyse_curve(eps, sig);
  EXPECT_EQ(a.peak_index, 4u);
  EXPECT_DOUBLE_EQ(a.final_ratio, 1.0);
  EXPECT_FALSE(a.post_peak_drop);
  EXPECT_EQ(a.fit_points, 3u);  // 40, 50, 60
}

TEST(CurveAnalysis, CurveWithoutPeakIsANamedError) {
  std::vector<double> eps, sig;
  for (int k = 0; k < 50; ++k) {
    eps.push_back(1e-4 * k);
    sig.push_back(2e10 * 1e-4 * k);
  }
  pd::CurveOptions opt;
  opt.source = "r.h5";
  const std::string msg = test::input_error_of([&] { pd::analyse_curve(eps, sig, opt); });
  EXPECT_TRUE(test::contains(msg, "r.h5: no peak: the stress still rises at the last row")) << msg;
  EXPECT_TRUE(test::contains(msg, "--max-strain")) << msg;
}

TEST(CurveAnalysis, NanAndInfAreNamedByRowAndArray) {
  std::vector<double> eps, sig;
  linear_curve(20e9, 1e-5, 400, 50, eps, sig);
  pd::CurveOptions opt;
  opt.source = "result.h5";
  opt.stress_name = "/history/stress";
  auto s = sig;
  s[3] = std::numeric_limits<double>::quiet_NaN();
  std::string msg = test::input_error_of([&] { pd::analyse_curve(eps, s, opt); });
  EXPECT_TRUE(test::contains(msg, "result.h5: row 3 of /history/stress is NaN")) << msg;
  auto e = eps;
  e[7] = std::numeric_limits<double>::infinity();
  msg = test::input_error_of([&] { pd::analyse_curve(e, sig); });
  EXPECT_TRUE(test::contains(msg, "row 7 of strain is infinite")) << msg;
}

TEST(CurveAnalysis, BadArraysAreNamedErrors) {
  const std::vector<double> none;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::analyse_curve(none, none); }), "empty"));
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::analyse_curve({0, 1, 2}, {0, 1}); }),
                  "strain has 3 rows but stress has 2"));
  // Tension-negative data: the peak is ≤ 0.
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::analyse_curve({0, 1, 2}, {0, -1, -2}); }), "≤ 0"));
}

TEST(CurveAnalysis, TooFewRowsInTheWindowSuggestMoreOutput) {
  // Coarse output: 0, 0.3 σ_c, σ_c, 0.5 σ_c: nothing between 0.4 and 0.6 before the peak.
  const std::string msg =
      test::input_error_of([] { pd::analyse_curve({0, 1e-3, 2e-3, 3e-3}, {0, 30e6, 100e6, 50e6}); });
  EXPECT_TRUE(test::contains(msg, "0 row(s)")) << msg;
  EXPECT_TRUE(test::contains(msg, "--output-every")) << msg;
  // One row in the window is still too few.
  EXPECT_TRUE(test::contains(test::input_error_of([] {
                    pd::analyse_curve({0, 1e-3, 2e-3, 3e-3}, {0, 50e6, 100e6, 50e6});
                  }),
                  "1 row(s)"));
  // Two rows at one strain: no slope.
  EXPECT_TRUE(test::contains(test::input_error_of([] {
                    pd::analyse_curve({0, 1e-3, 1e-3, 3e-3, 4e-3}, {0, 45e6, 55e6, 100e6, 50e6});
                  }),
                  "same strain"));
}

// The tangent at 0.5 σ_c (the paper's "slope at 50 % of σ_c") against closed forms.

TEST(CurveAnalysis, TangentAtHalfUcsOfAParabolaIsExact) {
  // σ = E0 ε − k ε² rises to σ_c = E0²/(4k) at ε_p = E0/(2k). σ = σ_c/2 at
  // ε₅₀ = ε_p (1 − 1/√2), where dσ/dε = E0 − 2k ε₅₀ = E0/√2. The quadratic fit through the
  // 0.4–0.6 σ_c band reproduces a parabola up to round-off, so kRel holds; the band's
  // straight-line fit Ē is a chord and differs by ≈ 0.4 % (checked > 0.1 %, so the two
  // definitions are told apart).
  const double E0 = 20e9, eps_p = 4e-3, k = E0 / (2 * eps_p), sc = E0 * E0 / (4 * k);
  std::vector<double> eps, sig;
  for (int r = 0; r <= 1000; ++r) {  // uneven rows: the fit must not rely on a regular grid
    const double e = eps_p * (r + 0.3 * std::sin(1.7 * r) * (r > 0 && r < 1000)) / 1000.0;
    eps.push_back(e);
    sig.push_back(E0 * e - k * e * e);
  }
  for (int r = 1; r <= 50; ++r) {
    eps.push_back(eps_p * (1 + 0.002 * r));
    sig.push_back(sc * (1 - 0.01 * r));
  }
  const auto a = pd::analyse_curve(eps, sig);
  EXPECT_NEAR(a.ucs, sc, 1e-6 * sc);  // the peak row is within a row of ε_p: σ off by O(h²)
  EXPECT_NEAR(a.tangent_modulus, E0 / std::sqrt(2.0), kRel * E0);
  EXPECT_NEAR(a.tangent_strain, eps_p * (1 - 1 / std::sqrt(2.0)), 1e-6 * eps_p);
  EXPECT_GT(a.tangent_points, 3u);
  EXPECT_GT(std::abs(a.youngs_modulus - a.tangent_modulus), 1e-3 * a.tangent_modulus);
}

TEST(CurveAnalysis, TangentIgnoresBeddingBelowItsWindow) {
  // Bedding: a soft start (E_b = 4 GPa) to 0.2 σ_c, then E = 25 GPa to the peak. The tangent
  // window 0.4–0.6 σ_c lies on the straight part: tangent and Ē are 25 GPa exactly, though
  // the secant from the origin is much lower.
  const double Eb = 4e9, E = 25e9, sc = 60e6, e_b = 0.2 * sc / Eb;
  std::vector<double> eps, sig;
  const double e_p = e_b + 0.8 * sc / E;
  for (int r = 0; r <= 600; ++r) {
    const double e = e_p * r / 600.0;
    eps.push_back(e);
    sig.push_back(e <= e_b ? Eb * e : 0.2 * sc + E * (e - e_b));
  }
  for (int r = 1; r <= 20; ++r) {
    eps.push_back(e_p * (1 + 0.01 * r));
    sig.push_back(sc * (1 - 0.02 * r));
  }
  const auto a = pd::analyse_curve(eps, sig);
  EXPECT_NEAR(a.tangent_modulus, E, kRel * E);
  EXPECT_NEAR(a.youngs_modulus, E, kRel * E);
  EXPECT_NEAR(a.tangent_strain, e_b + 0.3 * sc / E, kRel * e_p);
}

TEST(CurveAnalysis, TangentIsNaNWithFewerThanThreeRowsInItsWindow) {
  // Two rows in 0.4–0.6 σ_c: Ē (a line) exists, a quadratic does not.
  const std::vector<double> eps = {0, 1e-4, 2.2e-4, 2.8e-4, 5e-4, 6e-4}, sig = {0, 20e6, 44e6, 56e6, 100e6, 80e6};
  const auto a = pd::analyse_curve(eps, sig);
  EXPECT_EQ(a.fit_points, 2u);
  EXPECT_EQ(a.tangent_points, 2u);
  EXPECT_TRUE(std::isnan(a.tangent_modulus));
  EXPECT_NEAR(a.youngs_modulus, 12e6 / 0.6e-4, kRel * 2e11);
}

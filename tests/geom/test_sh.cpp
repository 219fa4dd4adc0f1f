// Spherical harmonics: the Y_n^m convention (closed forms, orthonormality, addition theorem),
// the file reader's checks, and meshing by radial projection of the icosphere.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/icosphere.hpp"
#include "geom/spherical_harmonics.hpp"
#include "geom/spherical_harmonics_mesh.hpp"
#include "geom/spherical_harmonics_read.hpp"
#include "test_rockgen_support.hpp"
#include "test_support.hpp"

namespace {

using std::numbers::pi;

// r(θ, φ) of the series with the single coefficient a_nm = value (m ≥ 0).
double single(int n, int m, std::complex<double> value, double theta, double phi) {
  auto c = geom::ShCoefficients::zeros(n);
  c.at(n, m) = value;
  return geom::sh_radius(c, theta, phi);
}

// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_K, as in Numerical Recipes).
void gauss_legendre(int K, std::vector<double>& x, std::vector<double>& w) {
  x.resize(K);
  w.resize(K);
  for (int i = 0; i < K; ++i) {
    double z = std::cos(pi * (i + 0.75) / (K + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = 0;
      for (int j = 1; j <= K; ++j) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2 * j - 1) * z * p1 - (j - 1) * p2) / j;
      }
      dp = K * (z * p0 - p1) / (z * z - 1);
      const double dz = p0 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = test::scratch_dir("sh_read_" + name) / (name + ".dat");
  std::ofstream(path) << text;
  return path.string();
}

// "%4d%4d%20.10f%20.10f" lines of a valid degree-N file with a_00 = 10, a_nm = small values.
std::string valid_file_text(int N) {
  std::string s;
  char line[128];
  for (int n = 0; n <= N; ++n)
    for (int m = n; m >= -n; --m) {
      const int am = std::abs(m);
      double re = n == 0 ? 10.0 : 0.01 * (n + am), im = am == 0 ? 0.0 : 0.003 * (n - am + 1);
      if (m < 0) {  // a_n,−m = (−1)^m conj(a_nm)
        const double sign = (am % 2) ? -1.0 : 1.0;
        re *= sign;
        im *= -sign;
      }
      std::snprintf(line, sizeof line, "%4d%4d%20.10f%20.10f\n", n, m, re, im);
      s += line;
    }
  return s;
}

void expect_sh_error(const std::string& path, const std::string& needle) {
  try {
    geom::read_sh_file(path);
    ADD_FAILURE() << path << ": expected an InputError containing '" << needle << "'";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Icosphere, CountsClosedOutwardAndUnit) {
  for (int level = 0; level <= 5; ++level) {
    const auto m = geom::icosphere(level);
    const std::size_t p = std::size_t(1) << (2 * level);  // 4^level
    EXPECT_EQ(m.num_vertices(), 10 * p + 2);
    EXPECT_EQ(m.num_faces(), 20 * p);
    EXPECT_EQ(test::closed_surface_problem(m), "") << "level " << level;
    for (std::size_t i = 0; i < m.num_vertices(); ++i)
      EXPECT_NEAR(std::hypot(m.V[3 * i], m.V[3 * i + 1], m.V[3 * i + 2]), 1.0, 1e-15);
    // Outward CCW ⇒ positive volume, below 4π/3 (inscribed) and converging to it: the
    // faceting deficit of a level-k icosphere falls by ~4 per level; 0.8 % at level 4.
    const double V = geom::enclosed_volume(m);
    EXPECT_GT(V, 0.0);
    EXPECT_LT(V, 4 * pi / 3);
    if (level == 4) {
      EXPECT_NEAR(V / (4 * pi / 3), 1.0, 0.01);
    }
  }
  EXPECT_THROW(geom::icosphere(-1), geom::InputError);
  EXPECT_THROW(geom::icosphere(9), geom::InputError);
}

TEST(SphericalHarmonics, ClosedFormsWithCondonShortleyPhase) {
  // r = 2 Re(a Y_n^m) for a single a_nm (m > 0), = a Y_n^0 for m = 0. Textbook forms of the
  // orthonormal Y_n^m with the (−1)^m phase. Tolerance: double round-off of the recurrences.
  const double th = 0.7, ph = 2.1, x = std::cos(th), s = std::sin(th);
  const std::complex<double> one{1, 0}, i{0, 1};
  auto twice_re = [&](double amp, int m, std::complex<double> a) {
    return 2 * (a * std::polar(amp, m * ph)).real();
  };
  EXPECT_NEAR(single(0, 0, one, th, ph), 1 / std::sqrt(4 * pi), 1e-15);
  EXPECT_NEAR(single(1, 0, one, th, ph), std::sqrt(3 / (4 * pi)) * x, 1e-15);
  EXPECT_NEAR(single(1, 1, one, th, ph), twice_re(-std::sqrt(3 / (8 * pi)) * s, 1, one), 1e-15);
  EXPECT_NEAR(single(2, 1, i, th, ph), twice_re(-std::sqrt(15 / (8 * pi)) * s * x, 1, i), 1e-15);
  EXPECT_NEAR(single(2, 2, one, th, ph), twice_re(0.25 * std::sqrt(15 / (2 * pi)) * s * s, 2, one), 1e-15);
  EXPECT_NEAR(single(3, 1, one, th, ph),
              twice_re(-0.125 * std::sqrt(21 / pi) * s * (5 * x * x - 1), 1, one), 1e-14);
  EXPECT_NEAR(single(3, 3, i, th, ph), twice_re(-0.125 * std::sqrt(35 / pi) * s * s * s, 3, i), 1e-14);
  EXPECT_NEAR(single(4, 0, one, th, ph),
              3.0 / 16 * std::sqrt(1 / pi) * (35 * x * x * x * x - 30 * x * x + 3), 1e-14);
  // The unit-vector form agrees with the angle form.
  auto c = geom::ShCoefficients::zeros(3);
  c.at(3, 2) = {0.4, -0.3};
  c.at(1, 1) = {0.2, 0.1};
  const double u[3] = {s * std::cos(ph), s * std::sin(ph), x};
  EXPECT_NEAR(geom::sh_radius_dir(c, u), geom::sh_radius(c, th, ph), 1e-15);
}

TEST(SphericalHarmonics, OrthonormalByQuadrature) {
  // Real basis: Y_n0, 2 Re Y_nm, −2 Im Y_nm (from a_nm = 1 and a_nm = i), whose Gram matrix
  // is diag(1, 2, 2) by the orthonormality of the Y_n^m. 16-point Gauss–Legendre in cosθ and
  // 33 trapezoid points in φ integrate every product with n, n' ≤ 12 exactly, so the
  // tolerance is round-off.
  const int N = 12, K = 16, J = 2 * K + 1;
  std::vector<double> xg, wg;
  gauss_legendre(K, xg, wg);
  struct Basis {
    int n, m;
    std::complex<double> a;
  };
  std::vector<Basis> basis;
  for (int n = 0; n <= N; ++n)
    for (int m = 0; m <= n; ++m) {
      basis.push_back({n, m, {1, 0}});
      if (m > 0) basis.push_back({n, m, {0, 1}});
    }
  const std::size_t B = basis.size();
  std::vector<double> values(B * K * J);
  for (std::size_t b = 0; b < B; ++b)
    for (int k = 0; k < K; ++k)
      for (int j = 0; j < J; ++j)
        values[(b * K + k) * J + j] = single(basis[b].n, basis[b].m, basis[b].a, std::acos(xg[k]), 2 * pi * j / J);
  double worst = 0;
  for (std::size_t b1 = 0; b1 < B; ++b1)
    for (std::size_t b2 = b1; b2 < B; ++b2) {
      double sum = 0;
      for (int k = 0; k < K; ++k)
        for (int j = 0; j < J; ++j)
          sum += wg[k] * (2 * pi / J) * values[(b1 * K + k) * J + j] * values[(b2 * K + k) * J + j];
      const double expected = b1 != b2 ? 0.0 : (basis[b1].m == 0 ? 1.0 : 2.0);
      worst = std::max(worst, std::abs(sum - expected));
    }
  EXPECT_LT(worst, 1e-12) << B << " basis functions";
}

TEST(SphericalHarmonics, StableAtHighDegree) {
  // Addition theorem: Σ_m |Y_n^m(θ, φ)|² = (2n+1)/(4π) for every direction. At n = 150 the
  // unnormalised P_n^m reach 1e300; the normalised recurrences stay accurate. P̄_nm is
  // recovered as r/2 at φ = 0 from the single coefficient a_nm = 1.
  for (int n : {30, 150}) {
    for (double th : {0.05, 1.0, 2.9}) {
      double sum = 0;
      for (int m = 0; m <= n; ++m) {
        const double r = single(n, m, {1, 0}, th, 0.0);
        sum += m == 0 ? r * r : 2 * (r / 2) * (r / 2);
      }
      EXPECT_NEAR(sum / ((2 * n + 1) / (4 * pi)), 1.0, 1e-10) << "n " << n << " theta " << th;
    }
  }
}

TEST(SphericalHarmonics, PureA00IsASphere) {
  // r = a_00 Y_0^0 = a_00 / sqrt(4π) in every direction; the mesh vertices lie on that
  // sphere to round-off, and the mesh volume is the level-4 icosphere's times r³.
  auto c = geom::ShCoefficients::zeros(4);
  c.at(0, 0) = {7.5, 0};
  const double R = 7.5 / std::sqrt(4 * pi);
  for (double th : {0.0, 0.3, pi / 2, 3.0})
    for (double ph : {0.0, 1.0, -2.5}) EXPECT_NEAR(geom::sh_radius(c, th, ph), R, 1e-14);
  const auto m = geom::sh_mesh(c, 4, -1, 1e-3);
  for (std::size_t i = 0; i < m.num_vertices(); ++i)
    EXPECT_NEAR(std::hypot(m.V[3 * i], m.V[3 * i + 1], m.V[3 * i + 2]), R * 1e-3, 1e-17);
  EXPECT_NEAR(geom::enclosed_volume(m) / (geom::enclosed_volume(geom::icosphere(4)) * std::pow(R * 1e-3, 3)),
              1.0, 1e-12);
  EXPECT_EQ(test::closed_surface_problem(m), "");
}

TEST(SphericalHarmonics, MaxDegreeTruncates) {
  auto c = geom::ShCoefficients::zeros(3);
  c.at(0, 0) = {10, 0};
  c.at(3, 1) = {0.5, 0.2};
  EXPECT_NEAR(geom::sh_radius(c, 0.4, 0.9, 2), 10 / std::sqrt(4 * pi), 1e-14);
  EXPECT_GT(std::abs(geom::sh_radius(c, 0.4, 0.9) - 10 / std::sqrt(4 * pi)), 1e-3);
}

TEST(SphericalHarmonics, NotStarShapedIsAnError) {
  // r = a_00/sqrt(4π) + a_10 sqrt(3/(4π)) cosθ is negative near θ = π when a_10 > a_00/sqrt(3).
  auto c = geom::ShCoefficients::zeros(1);
  c.at(0, 0) = {1, 0};
  c.at(1, 0) = {1, 0};
  try {
    geom::sh_mesh(c, 3);
    FAIL() << "expected an InputError";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not star-shaped"), std::string::npos) << e.what();
  }
  c.at(1, 0) = {0.5, 0};
  EXPECT_NO_THROW(geom::sh_mesh(c, 3));
  EXPECT_THROW(geom::sh_mesh(c, 3, -1, 0.0), geom::InputError);
}

TEST(ShFile, ReadsTheNistLayout) {
  const auto path = write_file("valid", valid_file_text(3));
  const auto c = geom::read_sh_file(path);
  EXPECT_EQ(c.n_max, 3);
  EXPECT_DOUBLE_EQ(c.at(0, 0).real(), 10.0);
  EXPECT_DOUBLE_EQ(c.at(3, 2).real(), 0.05);
  EXPECT_DOUBLE_EQ(c.at(3, 2).imag(), 0.006);
  // CRLF line ends and a trailing blank line are accepted.
  std::string crlf;
  for (char ch : valid_file_text(2)) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  EXPECT_EQ(geom::read_sh_file(write_file("crlf", crlf + "\n")).n_max, 2);
}

TEST(ShFile, NamesTheBadLine) {
  expect_sh_error("/nonexistent/x.dat", "cannot open");
  expect_sh_error(write_file("empty", ""), "no coefficients");
  std::string t = valid_file_text(2);
  // Line 3 is (1, 0): swap its m for 1 → order error on line 3.
  {
    std::string bad = t;
    bad.replace(bad.find("   1   0"), 8, "   1   1");
    expect_sh_error(write_file("order", bad), "line 3");
  }
  // Drop the last line: degree 2 incomplete.
  expect_sh_error(write_file("truncated", t.substr(0, t.rfind('\n', t.size() - 2) + 1)), "incomplete");
  // Flip the sign of Re a_{2,-1} (line 8; it is −0.03 = (−1)^1 Re a_21): symmetry broken.
  {
    std::string bad = t;
    bad.replace(bad.find("   2  -1       -0.0300000000"), 28, "   2  -1        0.0300000000");
    expect_sh_error(write_file("symmetry", bad), "line 8");
  }
  // Non-numeric field on line 2.
  {
    std::string bad = t;
    bad.replace(bad.find("0.0200000000"), 12, "0.02x0000000");
    expect_sh_error(write_file("garbage", bad), "line 2");
  }
  // Five fields.
  expect_sh_error(write_file("fields", "   0   0  1.0  0.0  7\n"), "line 1");
  // Im a_00 ≠ 0.
  expect_sh_error(write_file("imag", "   0   0  1.0  0.5\n"), "must be 0");
  // Blank line in the middle.
  {
    std::string bad = t;
    bad.insert(bad.find("   1   1"), "\n");
    expect_sh_error(write_file("blank", bad), "blank line");
  }
}

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/damage_raster.hpp"
#include "pd/plot.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

constexpr double kH = 1e-3;  // lattice spacing h [m]

/// A lattice cylinder D 20 × H 40 mm on the z axis, its bottom face at z = 0, points at
/// (i + ½) h: a broken band (φ = 1) at 20 mm ≤ z ≤ 24 mm — whole point layers, so their squares
/// of side h fill exactly that band — and one broken point off the section plane, at
/// y = 8.5 mm, z = 5.5 mm; every other point intact.
struct BrokenBand {
  std::vector<double> x, damage;
  pd::SampleInfo sample;

  BrokenBand() {
    sample.scheme = "bonds";
    sample.center = {0, 0, 0.02};
    sample.axis = {0, 0, 1};
    sample.diameter = 0.02;
    sample.height = 0.04;
    for (int k = 0; k < 40; ++k)
      for (int j = -10; j < 10; ++j)
        for (int i = -10; i < 10; ++i) {
          const double px = (i + 0.5) * kH, py = (j + 0.5) * kH, pz = (k + 0.5) * kH;
          if (px * px + py * py > 0.01 * 0.01) continue;
          x.insert(x.end(), {px, py, pz});
          const bool band = pz > 0.020 && pz < 0.024;
          const bool lone = i == 0 && j == 8 && k == 5;
          damage.push_back(band || lone ? 1.0 : 0.0);
        }
  }
};

/// The picture of positions x with the band's damage, at the lattice's spacing.
pd::DamageRaster picture(const BrokenBand& s, const std::vector<double>& x, const pd::SampleInfo& sample,
                         pd::DamageView view) {
  pd::DamageRasterOptions o;
  o.spacing = kH;
  o.view = view;
  return pd::render_damage(x, s.damage, sample, o);
}

/// The lateral coordinate and height of a pixel's centre [m].
double across(const pd::DamageRaster& r, int col) { return r.left + (col + 0.5) * r.pixel; }
double height(const pd::DamageRaster& r, int row) { return r.bottom + (row + 0.5) * r.pixel; }

}  // namespace

// Seen through, the band is broken where it is and nowhere else: every pixel whose centre
// lies inside 20–24 mm (0.2 mm in from the edges: a pixel is h/6 ≈ 0.17 mm) shows φ = 1,
// every pixel more than 0.2 mm outside it φ = 0 — but for the lone broken point, seen through
// the sample at its (a, z) = (0.5, 5.5) mm. The cylinder's inside is covered without a gap,
// and nothing is drawn beyond the outermost points' squares (a lattice point at 9.5 mm covers
// up to 10 mm).
TEST(ReportDamageRaster, ProjectionShowsTheBrokenBandWhereItIs) {
  const BrokenBand s;
  const pd::DamageRaster r = picture(s, s.x, s.sample, pd::DamageView::projection);
  EXPECT_NEAR(r.pixel, kH / 6, 1e-15);
  int band = 0, intact = 0, lone = 0;
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const double a = across(r, col), z = height(r, row);
      const float phi = r.at(col, row);
      if (std::abs(a) > 0.0106 || z < -0.0006 || z > 0.0406) {
        EXPECT_TRUE(std::isnan(phi)) << "a " << a << ", z " << z;
        continue;
      }
      if (std::abs(a) > 0.009 || z < 0.001 || z > 0.039) continue;  // the lattice's ragged rim
      ASSERT_FALSE(std::isnan(phi)) << "a gap inside the cylinder at a " << a << ", z " << z;
      const bool near_lone = std::abs(a - 0.0005) < 0.0007 && std::abs(z - 0.0055) < 0.0007;
      if (z > 0.0202 && z < 0.0238) {
        EXPECT_EQ(phi, 1.0f) << "a " << a << ", z " << z;
        ++band;
      } else if ((z < 0.0198 || z > 0.0242) && !near_lone) {
        EXPECT_EQ(phi, 0.0f) << "a " << a << ", z " << z;
        ++intact;
      }
      if (std::abs(a - 0.0005) < 0.0003 && std::abs(z - 0.0055) < 0.0003) {
        EXPECT_EQ(phi, 1.0f) << "the lone broken point, seen through";
        ++lone;
      }
    }
  EXPECT_GT(band, 1000);
  EXPECT_GT(intact, 10000);
  EXPECT_GT(lone, 4);
}

// The section holds the points within ±h of the plane y = 0 only: the band shows there as
// seen through, the lone broken point (8.5 mm behind the plane) does not.
TEST(ReportDamageRaster, SectionShowsOnlyThePointsNearThePlaneThroughTheAxis) {
  const BrokenBand s;
  const pd::DamageRaster r = picture(s, s.x, s.sample, pd::DamageView::section);
  int band = 0, lone = 0;
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const double a = across(r, col), z = height(r, row);
      if (std::abs(a) > 0.009 || z < 0.001 || z > 0.039) continue;
      const float phi = r.at(col, row);
      ASSERT_FALSE(std::isnan(phi)) << "a gap in the section at a " << a << ", z " << z;
      if (z > 0.0202 && z < 0.0238) {
        EXPECT_EQ(phi, 1.0f);
        ++band;
      } else if (z < 0.0198 || z > 0.0242) {
        EXPECT_EQ(phi, 0.0f) << "a " << a << ", z " << z;
      }
      if (std::abs(a - 0.0005) < 0.0003 && std::abs(z - 0.0055) < 0.0003) ++lone;
    }
  EXPECT_GT(band, 1000);
  EXPECT_GT(lone, 4);  // its place in the section is drawn, intact
  // Displaced points are drawn where they are: the sample shifted 5 mm along x shows its band
  // 5 mm to the right, and no point left of −5 mm.
  std::vector<double> shifted = s.x;
  for (std::size_t i = 0; i < shifted.size(); i += 3) shifted[i] += 0.005;
  const pd::DamageRaster m = picture(s, shifted, s.sample, pd::DamageView::section);
  for (int row = 0; row < m.height; ++row)
    for (int col = 0; col < m.width; ++col)
      if (across(m, col) < -0.0056) {
        EXPECT_TRUE(std::isnan(m.at(col, row)));
      }
}

// The picture is drawn in the sample's frame, whatever its axis: the same sample lying along
// x (its lateral coordinate along y, its depth along z) gives the same picture.
TEST(ReportDamageRaster, PictureFollowsTheSampleAxis) {
  const BrokenBand s;
  const pd::DamageRaster upright = picture(s, s.x, s.sample, pd::DamageView::section);
  std::vector<double> lying(s.x.size());
  for (std::size_t i = 0; i < s.x.size(); i += 3) {
    lying[i] = s.x[i + 2];      // height along x
    lying[i + 1] = s.x[i];      // across along y
    lying[i + 2] = s.x[i + 1];  // depth along z
  }
  pd::SampleInfo along_x = s.sample;
  along_x.axis = {1, 0, 0};
  along_x.center = {0.02, 0, 0};
  const pd::DamageRaster r = picture(s, lying, along_x, pd::DamageView::section);
  ASSERT_EQ(r.width, upright.width);
  ASSERT_EQ(r.height, upright.height);
  for (std::size_t k = 0; k < r.damage.size(); ++k)
    ASSERT_TRUE(r.damage[k] == upright.damage[k] || (std::isnan(r.damage[k]) && std::isnan(upright.damage[k]))) << k;
}

TEST(ReportDamageRaster, BadInputIsANamedError) {
  const BrokenBand s;
  pd::DamageRasterOptions o;
  EXPECT_THROW(pd::render_damage(s.x, s.damage, s.sample, o), geom::InputError);  // no spacing
  o.spacing = kH;
  std::vector<double> short_damage(s.damage.begin(), s.damage.end() - 1);
  EXPECT_THROW(pd::render_damage(s.x, short_damage, s.sample, o), geom::InputError);
  pd::SampleInfo flat = s.sample;
  flat.diameter = 0;
  EXPECT_THROW(pd::render_damage(s.x, s.damage, flat, o), geom::InputError);
  o.pixel = 1e-6;  // 26 000 pixels across
  EXPECT_THROW(pd::render_damage(s.x, s.damage, s.sample, o), geom::InputError);
}

// The sheet: a PNG (with its .raw bytes and .gp script) of two columns and two rows, one
// place empty ("no frame").
TEST(ReportDamageRaster, SheetIsAPngWithItsPicturesAndScript) {
  if (!pd::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const BrokenBand s;
  pd::DamageSheet sheet;
  sheet.title = "test sheet";
  sheet.column_titles = {"φ = 10 %\nseed 1", "φ = 20 %\nseed 1"};
  sheet.row_titles = {"seen through", "section"};
  const pd::DamageRaster p = picture(s, s.x, s.sample, pd::DamageView::projection);
  const pd::DamageRaster q = picture(s, s.x, s.sample, pd::DamageView::section);
  sheet.pictures = {p, p, q, pd::DamageRaster{}};
  sheet.captions = {"ε 0.3 %", "ε 0.3 %", "", ""};
  const auto dir = test::scratch_dir("damage_sheet");
  pd::plot_damage_sheet((dir / "damage_test.png").string(), sheet);
  std::ifstream in(dir / "damage_test.png", std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), 8);
  EXPECT_EQ(head, "\x89PNG\r\n\x1a\n");
  EXPECT_GT(fs::file_size(dir / "damage_test.png"), 5000u);
  // One byte a pixel of the three pictures.
  EXPECT_EQ(fs::file_size(dir / "damage_test.raw"), 2 * p.damage.size() + q.damage.size());
  EXPECT_TRUE(fs::exists(dir / "damage_test.gp"));
  sheet.captions.pop_back();
  EXPECT_THROW(pd::plot_damage_sheet((dir / "bad.png").string(), sheet), geom::InputError);
}

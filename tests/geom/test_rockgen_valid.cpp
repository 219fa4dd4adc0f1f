#include <gtest/gtest.h>

#include "geom/rockgen.hpp"
#include "geom/shape_measures.hpp"
#include "geom/validate_surface.hpp"

// Issue "Foundation": `rockgen -n 70` surfaces are closed and valid by the same CGAL checks
// mesh2points applies to scans (closed, manifold, one component, no self-intersection,
// outward), and their ESD lies in the requested range.
TEST(RockgenValid, SeventyRocksPassTheSurfaceValidation) {
  geom::RockgenOptions opt;  // 70 rocks, ESD 14–20 mm, seed 1
  const auto rocks = geom::generate_rocks(opt);
  ASSERT_EQ(rocks.size(), 70u);
  for (std::size_t i = 0; i < rocks.size(); ++i) {
    geom::Mesh m = rocks[i];
    geom::SurfaceReport r;
    ASSERT_NO_THROW(r = geom::validate_surface(m, "rock " + std::to_string(i)));
    EXPECT_FALSE(r.flipped) << "rock " << i << " was not outward";
    EXPECT_EQ(r.reoriented_faces, 0) << "rock " << i;
    const double esd = geom::shape_measures(rocks[i]).esd;
    // The ESD is the target of the draw up to the mesh's faceting (level 4: < 1 % in volume).
    EXPECT_GE(esd, opt.esd_min * (1 - 1e-9)) << "rock " << i;
    EXPECT_LE(esd, opt.esd_max * (1 + 1e-9)) << "rock " << i;
  }
}

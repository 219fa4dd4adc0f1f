// cement_sample (docs/cement.md) as its steps (cement_steps.hpp): the sample cylinder in the
// packing, the rocks it cuts and their points, the cement's geometry and points, and the
// sample model with its platens.
#include "pd/cement_sample.hpp"

#include <cmath>
#include <sstream>

#include "cement_steps.hpp"
#include "geom/error.hpp"
#include "pd/wrap_sample.hpp"
#include "geom/wall_timer.hpp"

namespace pd {

namespace {

using geom::InputError;
using namespace cement_detail;

/// The input with its rock bodies' materials at `horizon` [m], before anything (the platens'
/// horizon among them) is derived from the materials.
Model with_rock_horizon(Model m, double horizon) {
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies.kind[b] == static_cast<int>(BodyKind::rock))
      m.materials[static_cast<std::size_t>(m.bodies.material[b])].horizon = horizon;
  return m;
}

/// The sample's material rules: the rock bodies' s_c when one is given, and the rock–cement
/// bonds' s_c from the cement's (CementSampleOptions).
Model with_material_rules(Model m, const CementSampleOptions& opt) {
  if (opt.rock_critical_stretch >= 0)
    for (std::size_t b = 0; b < m.bodies.size(); ++b)
      if (m.bodies.kind[b] == static_cast<int>(BodyKind::rock))
        m.materials[static_cast<std::size_t>(m.bodies.material[b])].critical_stretch = opt.rock_critical_stretch;
  if (m.sample && opt.scheme != "none")
    m.sample->interface_critical_stretch = opt.interface_factor * opt.cement_material.critical_stretch;
  return m;
}

// The sample cut from the packing and cemented, before the material rules.
Model cement_geometry_sample(const Model& in, const CementSampleOptions& opt, CementSummary* summary) {
  CementSummary sum;
  auto log = [&](const std::string& line) {
    if (opt.log) opt.log(line);
  };
  if (opt.scheme == "none") {
    WrapOptions wrap = opt.wrap;
    wrap.test = opt.test;
    Model out = wrap_sample(in, wrap);
    if (summary) *summary = sum;
    return out;
  }
  check_cement_input(in, opt);
  const std::size_t B = in.bodies.size();
  geom::WallTimer timer;
  // A disc is cut, cemented and pointed in a frame where its axis is z (cement_steps.hpp).
  const bool disc = opt.test == "brazilian";
  const geom::SampleCylinder cyl = disc ? disc_cylinder(in, opt, sum) : sample_cylinder(in, opt, sum);
  const Model turned = disc ? to_disc_frame(in) : Model{};
  const Model& work = disc ? turned : in;

  // The rocks: cut (bodies independent: OpenMP, results joined in body order), then pointed.
  log("truncating " + std::to_string(B) + " rocks by the " + metres(2 * cyl.radius) + " x " + metres(cyl.height) +
      " cylinder at z = " + metres(cyl.z0));
  CutRocks cut = truncate_rocks(work, opt, cyl, sum);
  const ParticleOptions po = sample_particle_options(opt, cyl);
  const double grid_top = lattice_top(opt, cyl);
  discretise_rocks(cut, B, opt, po, grid_top, sum);
  const std::vector<RockBody>& rocks = cut.rocks;
  sum.seconds_truncate = timer.seconds();
  timer.restart();

  // The cement's geometry.
  geom::CementInput ci;
  for (const auto& r : rocks) ci.rocks.push_back(r.surface);
  ci.subtract = cut.subtract;
  ci.cylinder = cyl;
  geom::CementOptions co = opt.cement;
  co.scheme = opt.scheme;
  co.seed = opt.seed;
  log("scheme " + opt.scheme + (co.fill_voids ? " (every void filled)" : "") + ", " + std::to_string(rocks.size()) +
      " rock bodies");
  sum.geometry = geom::cement_geometry(ci, co);
  const geom::CementGeometry& g = sum.geometry;
  sum.seconds_cement = timer.seconds();
  timer.restart();

  // The cement's points (same rules as the rocks), then the model: rocks, then cement, then
  // (wrap_sample) the platens.
  log("discretising " + std::to_string(g.solids.size()) + " cement bodies (" + opt.cement_method + ")");
  const std::vector<geom::PointSample> cp = cement_points(work, rocks, ci, g, opt, po, grid_top, sum);
  Model m = sample_model(work, rocks, g, cp, co, cyl, opt, grid_top, sum);
  sum.seconds_points = timer.seconds();
  if (summary) *summary = std::move(sum);
  return m;
}

// The test and its disc: --test uniaxial or brazilian, a thickness in (0, D].
void check_test(const CementSampleOptions& opt) {
  if (opt.test != "uniaxial" && opt.test != "brazilian")
    throw InputError("--test '" + opt.test + "': use uniaxial (a D x H cylinder) or brazilian (a D x t disc)");
  if (opt.test != "brazilian" || opt.scheme == "none") return;
  if (!(opt.thickness > 0) || !std::isfinite(opt.thickness))
    throw InputError("--thickness " + std::to_string(opt.thickness) + " must be a positive length in metres: the "
                     "Brazilian disc's thickness t (default 0.025)");
  if (opt.thickness > opt.diameter)
    throw InputError("--thickness " + metres(opt.thickness) + " exceeds --diameter " + metres(opt.diameter) +
                     ": a Brazilian disc is at most as thick as it is wide (ASTM D3967: t/D 0.2-0.75); lower "
                     "--thickness or raise --diameter");
  if (!opt.truncate)
    throw InputError("--test brazilian cuts a disc: --no-truncate (the whole packing) cannot be one; leave it out");
}

}  // namespace

Model cement_sample(const Model& in, const CementSampleOptions& opt, CementSummary* summary) {
  if (!(opt.interface_factor > 0 && opt.interface_factor <= 10))
    throw InputError((std::ostringstream() << "--interface-factor " << opt.interface_factor
                      << " must be in (0, 10]: the rock–cement bonds' s_c as a multiple of the cement's "
                         "(default 0.5)").str());
  if (!std::isfinite(opt.rock_critical_stretch))
    throw InputError("--rock-critical-stretch must be a finite number (≥ 0; 0 = unbreakable)");
  if (!std::isfinite(opt.rock_horizon))
    throw InputError("--rock-horizon must be a finite length in metres (> 0; 0: the packing's)");
  if (opt.rediscretise_rocks && opt.scheme == "none")
    throw InputError("--rediscretise-rocks re-points the rocks of a cemented sample; --scheme none keeps its "
                     "input's points: drop the option or choose a scheme");
  if (opt.cement.fill_voids && opt.scheme != "bonds")
    throw InputError("--fill-voids fills every void with cement, the paper's scheme 1 at 50 %: use it with --scheme "
                     "bonds, not " + opt.scheme);
  if (opt.cement.fill_voids && opt.cement_method != "lattice")
    throw InputError("--fill-voids puts the cement points on the sample's lattice (the points in the cylinder and in "
                     "no rock): use --cement-method lattice, not " + opt.cement_method);
  check_test(opt);
  if (opt.rock_horizon > 0)
    return with_material_rules(cement_geometry_sample(with_rock_horizon(in, opt.rock_horizon), opt, summary), opt);
  return with_material_rules(cement_geometry_sample(in, opt, summary), opt);
}

}  // namespace pd

// mesh2points: closed particle surfaces -> peridynamic material points (DESIGN.md §1, §6).
#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "geom/error.hpp"
#include "pd/particles_from_surfaces.hpp"
#include "pd/write_model.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mesh2points: validate closed surfaces and discretise them into material points",
               "mesh2points"};
  cli::Common common;
  std::vector<std::string> inputs;
  std::string output, unit = "m", material = "rock", scale_range = "1:1";
  pd::ParticleOptions opt;
  pd::Material props;
  cli::input_file(common, app.add_option("surfaces", inputs, "closed surfaces, one particle each (STL, OBJ, PLY, OFF)")
                              ->required());
  app.add_option("-o,--output", output, "output particles.h5")->required();
  app.add_option("--unit", unit, "length unit of the surface files (every length option is in metres)")
      ->check(CLI::IsMember({"mm", "m"}))
      ->capture_default_str();
  app.add_option("--method", opt.method,
                 "tet: one point per tetrahedron of a CGAL Mesh_3 mesh (insphere centre); "
                 "lattice: cubic grid clipped by the surface")
      ->check(CLI::IsMember({"tet", "lattice"}))
      ->capture_default_str();
  cli::length(common, app.add_option("--spacing", opt.spacing, "target point spacing V^(1/3) [m]")->capture_default_str(),
              opt.spacing);
  app.add_option("--feature-angle", opt.feature_angle,
                 "tet: protect sharp edges deviating from flat by more than this [deg] (0 = none; "
                 "60 for boxes, cylinders)")
      ->capture_default_str();
  app.add_option("--material", material, "material of every body (paper defaults, DESIGN §4)")
      ->check(CLI::IsMember({"rock", "cement", "platen"}))
      ->capture_default_str();
  app.add_option("--repeat", opt.repeat, "copies of each surface (for packing)")
      ->capture_default_str();
  app.add_option("--scale-range", scale_range,
                 "MIN:MAX random scale of each copy about its centroid")
      ->capture_default_str();
  app.add_option("--seed", opt.seed, "seed of the random scales")->capture_default_str();
  auto* density = app.add_option("--density", props.density, "density [kg/m^3] (overrides the material's)");
  auto* ym = app.add_option("--youngs-modulus", props.youngs_modulus, "Young's modulus [Pa]");
  auto* nu = app.add_option("--poisson-ratio", props.poisson_ratio, "Poisson's ratio [-]");
  auto* sc = app.add_option("--critical-stretch", props.critical_stretch,
                            "critical bond stretch s_c [-] (0 = unbreakable)");
  auto* horizon = cli::length(common, app.add_option("--horizon", props.horizon, "PD horizon delta [m]"), props.horizon);
  cli::add_common(app, common);
  return cli::run(app, common, argc, argv, [&] {
    opt.unit = unit == "mm" ? 1e-3 : 1.0;
    const auto scale = cli::parse_pair(scale_range, "--scale-range", "MIN:MAX, e.g. 0.9:1.1", true);
    opt.scale_min = scale[0];
    opt.scale_max = scale[1];
    pd::Material m = pd::default_material(material);
    if (*density) m.density = props.density;
    if (*ym) m.youngs_modulus = props.youngs_modulus;
    if (*nu) m.poisson_ratio = props.poisson_ratio;
    if (*sc) m.critical_stretch = props.critical_stretch;
    if (*horizon) m.horizon = props.horizon;
    pd::check_material(m, output);
    opt.material = m;
    opt.kind = material == "cement" ? pd::BodyKind::cement
             : material == "platen" ? pd::BodyKind::platen : pd::BodyKind::rock;
    cli::Progress progress("mesh2points", "surfaces", static_cast<double>(inputs.size()), common.quiet);
    opt.progress = [&](std::size_t done, std::size_t) { progress.update(static_cast<double>(done)); };
    std::vector<pd::SurfaceSummary> summary;
    pd::Model model = pd::particles_from_surfaces(inputs, opt, &summary);
    model.info.creator = common.creator;
    model.info.created = cli::now_iso();
    pd::write_model(output, model);
    progress.finish(std::to_string(model.points.size()) + " points, " +
                    std::to_string(model.bodies.size()) + " bodies -> " + output);
    for (const auto& s : summary) {
      // DESIGN §1: a tet volume correction above 2 % means the spacing is too coarse.
      if (std::abs(s.volume_correction - 1.0) > 0.02)
        std::fprintf(stderr, "mesh2points: warning: %s: point volumes corrected by %.2f %% "
                     "(coarse spacing for this shape: try a smaller --spacing)\n",
                     s.file.c_str(), 100 * (s.volume_correction - 1.0));
      if (!common.quiet)
        std::fprintf(stderr, "  %s: %zu points, median spacing %.3g mm, V = %.4g mm^3, "
                     "uncorrected volume error %+.3f %%%s\n",
                     s.file.c_str(), s.points, s.median_spacing * 1e3, s.volume * 1e9,
                     100 * s.uncorrected_error,
                     s.flipped ? ", orientation flipped to outward" : "");
    }
  });
}

// cement: cuts a test sample out of a packing, builds its cement phase by one of the paper's
// three schemes, adds the platens (DESIGN.md §1, §6; docs/cement.md). This front end parses
// options and calls the library.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "geom/error.hpp"
#include "geom/write_stl.hpp"
#include "pd/cement_sample.hpp"
#include "pd/read_model.hpp"
#include "pd/write_model.hpp"

namespace {

// Warnings (also under --quiet): a sample cut partly from a loose layer, or whose rock fraction
// is outside the paper's (its samples hold 48-52 % rock: docs/cement.md, "Cut window").
void warn_fractions(const pd::CementSummary& s, const pd::CementSampleOptions& opt) {
  if (!opt.truncate) return;
  if (!s.window_in_dense)
    std::fprintf(stderr,
                 "cement: warning: the bed's dense interior (z %.4g..%.4g m) is shorter than the sample's %.4g m: the "
                 "sample includes the loose layer at the bed's bottom or top; pack more particles\n",
                 s.dense_bottom, s.dense_top, opt.test == "brazilian" ? opt.diameter : opt.height);
  if (s.rock_fraction >= 0.48 && s.rock_fraction <= 0.52) return;
  const bool wall = s.rock_fraction < 0.48 && opt.diameter > s.mould_diameter - 2 * s.mean_size * (1 - 1e-9);
  std::fprintf(stderr,
               "cement: warning: the sample's rock fraction %.4f is outside the paper's 0.50 +- 0.02 (the bed's dense "
               "interior over the sample's disc: %.3f)%s\n",
               s.rock_fraction, s.bed_plateau,
               wall ? "; the sample reaches into the loose layer along the mould's wall: pack in a mould at least "
                      "D + 2 d wide (d the mean rock size), e.g. pipelines/Makefile's PACK_MOULD"
                    : "");
}

// The schemes an option acts in: the library ignores it in the others, so giving it there is a
// mistake the user should hear of (a `none` sample is the input as it is, plus platens).
struct SchemeOption {
  const char* name;
  std::vector<std::string> schemes;
};
const std::vector<std::string> cemented = {"bonds", "clogs", "clogs-defects"};
const std::vector<std::string> clogged = {"clogs", "clogs-defects"};
const std::vector<SchemeOption> scheme_options = {
    {"--cement-fraction", cemented},       {"--diameter", cemented},
    {"--height", cemented},                {"--no-truncate", cemented},
    {"--thickness", cemented},
    {"--bond-gap", cemented},              {"--spacing", cemented},
    {"--cement-method", cemented},         {"--rock-method", cemented},
    {"--min-point-distance", cemented},    {"--seed", cemented},
    {"--min-cement-body", cemented},
    {"--max-bond-radius", cemented},       {"--bond-depth", cemented},
    {"--bond-segments", cemented},         {"--lattice-spacing", cemented},
    {"--cylinder-segments", cemented},     {"--cement-density", cemented},
    {"--cement-youngs-modulus", cemented}, {"--cement-poisson-ratio", cemented},
    {"--cement-critical-stretch", cemented}, {"--cement-horizon", cemented},
    {"--interface-factor", cemented},      {"--rediscretise-rocks", cemented},
    {"--fill-voids", {"bonds"}},           {"--initial-bond-fraction", clogged},
    {"--clogs", clogged},                  {"--clog-void", clogged},
    {"--clog-level", clogged},             {"--band-width", {"clogs-defects"}},
    {"--band-max-tilt", {"clogs-defects"}}, {"--defect-fraction", {"clogs-defects"}},
};

// What --fill-voids makes idle: every void is cement, so no bond is built.
const std::vector<const char*> bond_options = {"--bond-gap", "--max-bond-radius", "--bond-depth", "--bond-segments"};

// --height sizes the uniaxial cylinder only, --thickness the Brazilian disc only.
void refuse_test_options(const CLI::App& app, const std::string& test) {
  if (test == "brazilian" && app.get_option("--height")->count())
    throw geom::InputError("--height has no effect with --test brazilian (a D x t disc): give its thickness with "
                           "--thickness, or leave --height out");
  if (test != "brazilian" && app.get_option("--thickness")->count())
    throw geom::InputError("--thickness has no effect with --test " + test + " (a D x H cylinder): add --test "
                           "brazilian for a disc, or leave --thickness out");
}

// Refuses an option given (on the command line or in --config) that has no effect with this
// --scheme, or --diameter/--height with --no-truncate (the sample is then the whole packing),
// or a bond option with --fill-voids, or tet cement points there (the fill's points are the
// lattice's).
void refuse_idle_options(const CLI::App& app, const std::string& scheme, bool no_truncate, bool fill_voids,
                         const std::string& cement_method, const std::string& test) {
  for (const auto& o : scheme_options) {
    if (!app.get_option(o.name)->count()) continue;
    if (std::find(o.schemes.begin(), o.schemes.end(), scheme) != o.schemes.end()) continue;
    std::string where;
    for (const auto& s : o.schemes) where += (where.empty() ? "" : ", ") + s;
    throw geom::InputError(std::string(o.name) + " has no effect with --scheme " + scheme +
                           (scheme == "none" ? " (the input as it is, plus platens)" : "") +
                           ": it acts in --scheme " + where + " only; leave it out or change the scheme");
  }
  if (no_truncate)
    for (const char* name : {"--diameter", "--height"})
      if (app.get_option(name)->count())
        throw geom::InputError(std::string(name) + " has no effect with --no-truncate (the sample is the whole "
                               "packing: D the mould's, H the rocks' extent); leave one of them out");
  refuse_test_options(app, test);
  if (!fill_voids) return;
  for (const char* name : bond_options)
    if (app.get_option(name)->count())
      throw geom::InputError(std::string(name) + " has no effect with --fill-voids (every void of the sample is "
                             "cement: no bonds are built); leave it out");
  if (cement_method != "lattice")
    throw geom::InputError("--cement-method " + cement_method + " cannot discretise the cement of --fill-voids, "
                           "whose points are the sample grid's points in the cylinder and in no rock: leave "
                           "--cement-method out or give lattice (the default with --fill-voids)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cement: cut a test sample from a packing, cement it (paper §4.3 schemes) and add loading platens",
               "cement"};
  cli::Common common;
  std::string input, output, stl_dir;
  pd::CementSampleOptions opt;
  opt.scheme = "none";
  geom::CementOptions& c = opt.cement;
  pd::WrapOptions& wrap = opt.wrap;
  bool no_truncate = false;
  bool fill_voids = false;
  pd::Material props;
  cli::input_file(common, app.add_option("input", input, "packing.h5 (or particles.h5)")->required());
  app.add_option("-o,--output", output, "output sample.h5")->required();
  app.add_option("--scheme", opt.scheme,
                 "none: only platens (any body can then be loaded); bonds: cement cylinders between "
                 "close rocks (paper scheme 1); clogs: bonds + irregular clogs (scheme 2); "
                 "clogs-defects: bonds + clogs in clusters apart, a clog-free band, missing bonds (scheme 3)")
      ->check(CLI::IsMember({"none", "bonds", "clogs", "clogs-defects"}))
      ->capture_default_str();
  app.add_option("--cement-fraction", c.cement_fraction,
                 "target cement volume / sample cylinder volume [-]; with --fill-voids the paper's fraction the "
                 "sample stands for (default then 0.5), within 0.1 of the fill's")
      ->capture_default_str();
  app.add_flag("--fill-voids", fill_voids,
               "bonds: fill every void of the sample cylinder with cement (cylinder less rocks: the paper's "
               "two-phase 50 % sample of scheme 1); the achieved fraction is the void fraction, 1 - rock fraction; "
               "cement points on the sample's lattice");
  cli::length(common, app.add_option("--diameter", opt.diameter, "sample diameter D [m]")->capture_default_str(),
              opt.diameter);
  cli::length(common, app.add_option("--height", opt.height, "sample height H [m]")->capture_default_str(),
              opt.height);
  app.add_option("--test", opt.test,
                 "uniaxial: a D x H cylinder along z; brazilian: a D x t disc on its edge (axis x) loaded across its "
                 "vertical diameter, indirect tension (ASTM D3967); with --scheme none the input is that disc")
      ->check(CLI::IsMember({"uniaxial", "brazilian"}))
      ->capture_default_str();
  cli::length(common,
              app.add_option("--thickness", opt.thickness, "--test brazilian: disc thickness t along x, at most D [m]")
                  ->capture_default_str(),
              opt.thickness);
  app.add_flag("--no-truncate", no_truncate,
               "keep the whole packing (D: mould diameter, H: rock extent) instead of cutting a D x H cylinder");
  cli::length(common, app.add_option("--bond-gap", c.bond_gap, "rocks closer than this get a bond [m]")
                          ->capture_default_str(),
              c.bond_gap);
  cli::length(common,
              app.add_option("--spacing", opt.spacing, "point spacing of cut rocks and of the cement (as mesh2points) [m]")
                  ->capture_default_str(),
              opt.spacing);
  app.add_option("--cement-method", opt.cement_method,
                 "cement points: tet (one per Mesh_3 tetrahedron, as mesh2points) or lattice")
      ->check(CLI::IsMember({"tet", "lattice"}))
      ->capture_default_str();
  app.add_option("--rock-method", opt.rock_method,
                 "points of the rocks the cylinder cuts: tet or lattice (use the packing's method)")
      ->check(CLI::IsMember({"tet", "lattice"}))
      ->capture_default_str();
  app.add_option("--min-point-distance", opt.min_point_distance,
                 "remove cement points closer than this x --spacing to a rock point, keeping the "
                 "cement's volume (0 = none) [-]")
      ->capture_default_str();
  app.add_option("--min-cement-body", opt.min_cement_body,
                 "drop cement bodies smaller than this x --spacing^3: below the resolution, their few fine "
                 "points are stiffer than the stable time step allows (0 = keep all) [-]")
      ->capture_default_str();
  app.add_flag("--drop-unresolved", opt.drop_unresolved,
               "drop the cut rock pieces and cement bodies that --spacing cannot point (they would get a finer "
               "lattice), once the cement is made: below the resolution, their fine points cut the measured "
               "time step (docs/solver.md §5)");
  app.add_option("--seed", opt.seed, "seed: sample position, bond jitter, clogs, band")->capture_default_str();
  app.add_option("--initial-bond-fraction", c.initial_bond_fraction,
                 "clogs, clogs-defects: the bonds' fraction before the clogs grow [-]")
      ->capture_default_str();
  app.add_option("--max-bond-radius", c.max_bond_radius_ratio,
                 "bond radius cap / equivalent diameter of the smaller rock [-]")
      ->capture_default_str();
  app.add_option("--bond-depth", c.bond_depth_ratio,
                 "bond ends lie this fraction of the rock's chord inside each rock [-]")
      ->capture_default_str();
  app.add_option("--bond-segments", c.bond_segments, "polygon sides of a bond cylinder")->capture_default_str();
  app.add_option("--clogs", c.clog_count, "number of clog burgeons (0: one per --clog-void of void)")
      ->capture_default_str();
  app.add_option("--clog-void", c.clog_void_per_burgeon, "void volume per clog burgeon [m^3]")->capture_default_str();
  app.add_option("--clog-level", c.clog_level, "icosphere level of a burgeon mesh (3: 1,280 faces)")
      ->capture_default_str();
  cli::length(common,
              app.add_option("--band-width", c.band_width, "clogs-defects: width of the clog-free band [m]")
                  ->capture_default_str(),
              c.band_width);
  app.add_option("--band-max-tilt", c.band_max_tilt,
                 "clogs-defects: largest angle of the band's normal from the axis [deg]")
      ->capture_default_str();
  app.add_option("--defect-fraction", c.defect_fraction,
                 "clogs-defects: share of the bonds meeting the band left out [-] (spanning ones always)")
      ->capture_default_str();
  cli::length(common,
              app.add_option("--lattice-spacing", c.lattice_spacing,
                             "spacing of the void lattice that sets the growth factors and checks the volume [m]")
                  ->capture_default_str(),
              c.lattice_spacing);
  app.add_option("--cylinder-segments", opt.cylinder_segments, "polygon sides of the sample cylinder mesh")
      ->capture_default_str();
  auto* density = app.add_option("--cement-density", props.density, "cement density [kg/m^3] (default: paper's 2300)");
  auto* ym = app.add_option("--cement-youngs-modulus", props.youngs_modulus, "cement Young's modulus [Pa] (20e9)");
  auto* nu = app.add_option("--cement-poisson-ratio", props.poisson_ratio, "cement Poisson's ratio [-] (0.2)");
  auto* sc = app.add_option("--cement-critical-stretch", props.critical_stretch, "cement critical stretch [-] (1e-4)");
  auto* horizon =
      cli::length(common, app.add_option("--cement-horizon", props.horizon, "cement PD horizon [m] (0.01)"), props.horizon);
  app.add_option("--interface-factor", opt.interface_factor,
                 "s_c of the rock-cement bonds = this x the cement's s_c [-] (0.5: the interfacial zone is "
                 "weaker than the paste; DESIGN.md §3.3)")
      ->capture_default_str();
  app.add_option("--rock-critical-stretch", opt.rock_critical_stretch,
                 "s_c of the rock bodies' material [-] (< 0: the packing's; pipelines: the calibrated granite)")
      ->capture_default_str();
  cli::length(common,
              app.add_option("--rock-horizon", opt.rock_horizon,
                             "PD horizon of the rock bodies' material [m] (0: the packing's; set it with "
                             "--rediscretise-rocks at another spacing than the packing's points)")
                  ->capture_default_str(),
              opt.rock_horizon, true);
  app.add_flag("--rediscretise-rocks", opt.rediscretise_rocks,
               "new points at --spacing for every rock, whole ones too (default: whole rocks keep the packing's "
               "points); one packing then gives samples of any resolution");
  app.add_option("--platens", wrap.platen_mode, "body: PD discs of the platen material (10x rock E); rigid: planes")
      ->check(CLI::IsMember({"body", "rigid"}))
      ->capture_default_str();
  cli::length(common,
              app.add_option("--platen-thickness", wrap.platen_thickness, "platen disc thickness [m]")
                  ->capture_default_str(),
              wrap.platen_thickness);
  cli::length(common,
              app.add_option("--platen-diameter", wrap.platen_diameter, "platen diameter [m] (0 = 1.2 x sample diameter)")
                  ->capture_default_str(),
              wrap.platen_diameter, true);
  cli::length(common,
              app.add_option("--platen-spacing", wrap.spacing, "platen point spacing [m] (0 = median spacing of the sample)")
                  ->capture_default_str(),
              wrap.spacing, true);
  app.add_option("--platen-youngs-modulus", wrap.platen.youngs_modulus, "platen E [Pa]")->capture_default_str();
  app.add_option("--stl", stl_dir, "also write every rock and cement surface as STL into this folder");
  cli::add_common(app, common);
  return cli::run(app, common, argc, argv, [&] {
    if (fill_voids && !app.get_option("--cement-method")->count()) opt.cement_method = "lattice";
    refuse_idle_options(app, opt.scheme, no_truncate, fill_voids, opt.cement_method, opt.test);
    opt.truncate = !no_truncate;
    c.fill_voids = fill_voids;
    if (fill_voids && !app.get_option("--cement-fraction")->count()) c.cement_fraction = 0.5;
    pd::Material& m = opt.cement_material;
    if (*density) m.density = props.density;
    if (*ym) m.youngs_modulus = props.youngs_modulus;
    if (*nu) m.poisson_ratio = props.poisson_ratio;
    if (*sc) m.critical_stretch = props.critical_stretch;
    if (*horizon) m.horizon = props.horizon;
    pd::check_material(m, "cement material");
    if (!common.quiet) opt.log = [](const std::string& line) { std::cerr << "cement: " << line << "\n"; };
    pd::Model in = pd::read_model(input, {pd::Stage::particles, pd::Stage::packing}, "cement");
    pd::CementSummary s;
    pd::Model out = pd::cement_sample(in, opt, &s);
    out.info.creator = common.creator;
    out.info.created = cli::now_iso();
    pd::write_model(output, out);
    if (!stl_dir.empty()) {
      std::filesystem::create_directories(stl_dir);
      for (std::size_t b = 0; b < out.bodies.size(); ++b) {
        if (out.bodies.kind[b] == static_cast<int>(pd::BodyKind::platen)) continue;
        std::string name = out.bodies.name[b];
        for (char& ch : name)
          if (ch == '#' || ch == '/') ch = '_';
        geom::write_stl(out.bodies.surface[b], stl_dir + "/" + name + ".stl", "pdcgm cement body " + name);
      }
    }
    if (common.quiet) {
      if (opt.scheme != "none") warn_fractions(s, opt);
      return;
    }
    const auto& g = s.geometry;
    std::fprintf(stderr, "cement: %s: %zu points, %zu bodies, D = %.4g m, H0 = %.4g m, platens %s\n", output.c_str(),
                 out.points.size(), out.bodies.size(), out.sample->diameter, out.sample->height,
                 out.sample->platen_mode.c_str());
    if (out.sample->test == "brazilian")
      std::fprintf(stderr, "cement: Brazilian disc D = %.4g m, t = %.4g m (axis x, loaded along z)\n",
                   out.sample->diameter, out.sample->thickness);
    if (opt.scheme == "none") return;
    std::fprintf(stderr,
                 "cement: sample z0 = %.4g m (bed over the sample's disc: top %.4g m above the floor, dense interior "
                 "z %.4g..%.4g m at rock fraction %.3f, d = %.3g mm); rocks: %d in, %d inside, %d cut (%d pieces), "
                 "%d dropped, %d pieces unresolved; %zu rock points\n",
                 s.sample_z0, s.packing_height, s.dense_bottom, s.dense_top, s.bed_plateau, 1e3 * s.mean_size,
                 s.rocks_in, s.rocks_inside, s.rocks_cut, s.rock_pieces, s.rocks_dropped, s.rock_pieces_unresolved,
                 s.rock_points);
    int kept = 0;
    for (auto k : g.bond_kept) kept += k;
    if (fill_voids)
      std::fprintf(stderr, "cement: every void filled (no bonds): ");
    else
      std::fprintf(stderr, "cement: %zu bonds (%d kept), bond factor %.4g, %zu clogs, clog factor %.4g; ",
                   g.bond_kept.size(), kept, g.bond_scale, g.clog_centre.size() / 3, g.clog_scale);
    std::fprintf(stderr,
                 "%d cement bodies (%d at a finer spacing, %d too small dropped, %d unresolved dropped), %zu cement points (%zu thinned), %zu in a rock; %zu points "
                 "thinned between touching bodies, %zu above the grid's top layer, %zu of whole rocks beyond its end "
                 "layers\n",
                 s.cement_bodies, s.cement_bodies_refined, s.cement_bodies_too_small, s.cement_bodies_unresolved, s.cement_points, s.cement_points_thinned,
                 s.cement_points_in_rock, s.points_thinned, s.points_above_top, s.whole_rock_points_clipped);
    std::fprintf(stderr,
                 "cement: fractions: cement %.4f (target %.4f, lattice check %.4f), rock %.4f, void %.4f; "
                 "%.1f s truncation, %.1f s cement (%.1f s Booleans), %.1f s points\n",
                 s.cement_fraction, g.target_fraction, g.lattice_fraction, s.rock_fraction, s.void_fraction,
                 s.seconds_truncate, s.seconds_cement, g.seconds_booleans, s.seconds_points);
    warn_fractions(s, opt);
  });
}

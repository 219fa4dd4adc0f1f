// pack: particles -> a dense packing in a cylindrical mould (DESIGN.md §1, §6; docs/pack.md).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "geom/error.hpp"
#include "pd/pack.hpp"
#include "pd/read_model.hpp"
#include "pd/write_model.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pack: place particles in a cylindrical mould and condense them under a body force of "
               "magnitude rho*g with frictional contact until at rest",
               "pack"};
  cli::Common common;
  std::string input, output, model = "rigid", body_force = "gravity", scale_range = "1:1";
  pd::PackOptions opt;
  cli::input_file(common, app.add_option("particles", input, "particles.h5 (stage particles: each body one particle)")
                              ->required());
  app.add_option("-o,--output", output, "output packing.h5")->required();
  app.add_option("--count", opt.count, "number of particles, cycling through the input's bodies")
      ->capture_default_str();
  cli::length(common, app.add_option("--mould-diameter", opt.mould_diameter, "inner diameter of the mould [m]")
                          ->capture_default_str(),
              opt.mould_diameter);
  app.add_option("--model", model, "rigid: rigid bodies (fast); pd: deformable PD particles (the paper's)")
      ->check(CLI::IsMember({"rigid", "pd"}))
      ->capture_default_str();
  // pdsolve's --friction is the platens' friction: say which one this is; --contact-friction
  // is pdsolve's name for the same friction between bodies.
  app.add_option("--friction,--contact-friction", opt.contact.friction,
                 "particle friction: the friction coefficient between two particles while packing (pdsolve's "
                 "--contact-friction; not the platens' friction, pdsolve's --platen-friction)")
      ->capture_default_str();
  app.add_option("--mould-friction", opt.mould_friction,
                 "friction coefficient between a particle and the mould (< 0: the particle --friction)")
      ->capture_default_str();
  app.add_option("--body-force", body_force,
                 "gravity: down onto the floor; isotropic: towards the mould's axis and mid-height")
      ->check(CLI::IsMember({"gravity", "isotropic"}))
      ->capture_default_str();
  app.add_option("--gravity", opt.gravity, "g = |f|/rho [m/s^2]")->capture_default_str();
  app.add_option("--seed", opt.seed, "seed of rotations, scales and positions")->capture_default_str();
  app.add_option("--scale-range", scale_range, "MIN:MAX random scale of each particle about its centroid")
      ->capture_default_str();
  app.add_option("--contact-stiffness", opt.contact.stiffness,
                 "touch-aware contact stiffness s [N/m] (0: rigid: one ball under one particle weight overlaps --overlap-ratio; pd: 550e6)")
      ->capture_default_str();
  app.add_option("--ball-radius", opt.ball_radius,
                 "rigid model: radius of the contact balls / median surface-point spacing")
      ->capture_default_str();
  cli::length(common,
              app.add_option("--ball-spacing", opt.ball_spacing,
                             "rigid model: spacing of the contact balls on the surface meshes [m] (0: the surface "
                             "points' median)")
                  ->capture_default_str(),
              opt.ball_spacing, true);
  app.add_option("--overlap-ratio", opt.overlap_ratio,
                 "rigid model, automatic stiffness: overlap of one ball under one particle's weight / ball radius")
      ->capture_default_str();
  app.add_option("--damping", opt.contact.damping_ratio, "contact damping ratio zeta")->capture_default_str();
  cli::length(common,
              app.add_option("--contact-radius", opt.contact.contact_radius,
                             "contact radius r_c [m] (0: rigid 2.2 x ball radius; pd 1.5 x point spacing)")
                  ->capture_default_str(),
              opt.contact.contact_radius, true);
  cli::length(common,
              app.add_option("--skin", opt.contact.skin, "Verlet skin of the contact search [m] (0: automatic)")
                  ->capture_default_str(),
              opt.contact.skin, true);
  app.add_option("--drag", opt.drag, "mass-proportional drag gamma [1/s] (f = -gamma m v)")->capture_default_str();
  app.add_option("--time-step", opt.time_step, "time step [s] (0: safety x stable estimate)")->capture_default_str();
  app.add_option("--safety-factor", opt.safety_factor, "fraction of the stable step estimate")->capture_default_str();
  app.add_option("--kinetic-tolerance", opt.kinetic_tolerance,
                 "rest: kinetic energy / (sum M g d) below this")
      ->capture_default_str();
  app.add_option("--unbalanced-tolerance", opt.unbalanced_tolerance,
                 "rest: mean |net force| / (M g) below this")
      ->capture_default_str();
  app.add_option("--max-time", opt.max_time, "simulated time limit [s]")->capture_default_str();
  app.add_option("--check-every", opt.check_every, "steps between rest checks and history rows")
      ->capture_default_str();
  app.add_option("--pd-modulus-scale", opt.pd_modulus_scale,
                 "pd model: Young's modulus x this while packing (1 = the particles' own)")
      ->capture_default_str();
  cli::add_common(app, common);
  return cli::run(app, common, argc, argv, [&] {
    opt.model = pd::pack_model_from_string(model);
    opt.body_force = pd::body_force_kind_from_string(body_force);
    const auto scale = cli::parse_pair(scale_range, "--scale-range", "MIN:MAX, e.g. 0.9:1.1", true);
    opt.scale_min = scale[0];
    opt.scale_max = scale[1];
    const pd::Model particles = pd::read_model(input, {pd::Stage::particles}, "pack");
    // The run ends at rest, usually well before --max-time: the ETA is an upper bound.
    cli::Progress bar("pack", "simulated s (ETA to --max-time at most)", opt.max_time, common.quiet);
    opt.progress = [&](const pd::PackProgress& p) {
      char extra[160];
      std::snprintf(extra, sizeof extra, "step %llu, kinetic %.2e, unbalanced %.3f",
                    static_cast<unsigned long long>(p.step), p.kinetic_ratio, p.unbalanced);
      bar.update(p.time, extra);
    };
    pd::PackReport r;
    pd::Model packing = pd::pack(particles, opt, &r);
    packing.info.creator = common.creator;
    packing.info.created = cli::now_iso();
    pd::write_model(output, packing);
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s: %d particles, %s after %llu steps of %.3g s (%.3g s simulated, %.1f s wall); rock fraction "
                  "%.4f (r <= %.1f mm, z %.1f..%.1f mm), coordination %.2f, bed height %.1f mm, largest "
                  "penetration %.2f %% of d = %.2f mm",
                  output.c_str(), opt.count, r.converged ? "at rest" : "NOT at rest",
                  static_cast<unsigned long long>(r.steps), r.time_step, r.time, r.wall_seconds, r.rock_fraction,
                  r.region_radius * 1e3, r.region_bottom * 1e3, r.region_top * 1e3, r.coordination_number,
                  r.height * 1e3, 100 * r.max_penetration, r.mean_size * 1e3);
    bar.finish(line);
    if (!common.quiet) {
      // Where the bed is loose (docs/pack.md §5): the wall's, floor's and top's layers.
      const auto row = [](const std::vector<double>& v) {
        std::string out;
        char cell[16];
        for (double f : v) std::snprintf(cell, sizeof cell, " %.3f", f), out += cell;
        return out;
      };
      std::fprintf(stderr, "pack: rock fraction by radius (annuli of d/2 from the axis to the wall, central heights):%s\n",
                   row(r.fraction_by_radius).c_str());
      std::fprintf(stderr, "pack: rock fraction by height (slabs of d/2 from the floor, the mould's cross-section):%s\n",
                   row(r.fraction_by_height).c_str());
    }
    if (!r.converged)
      std::fprintf(stderr, "pack: warning: not at rest after %.3g s (kinetic %.2e > %.1e or unbalanced %.3f > %.3f); "
                   "raise --max-time\n", r.time, r.kinetic_ratio, opt.kinetic_tolerance, r.unbalanced,
                   opt.unbalanced_tolerance);
    // The paper's samples hold 48-52 % rock (Mohajerani et al. 2022, §4.1).
    if (r.rock_fraction < 0.48 || r.rock_fraction > 0.52)
      std::fprintf(stderr, "pack: warning: the central rock fraction %.4f is outside the paper's 0.50 +- 0.02%s\n",
                   r.rock_fraction,
                   r.region_radius < 2 * r.mean_size
                       ? " (the central region is narrower than 4 particle sizes: a few particles move it by "
                         "hundredths; a wider mould measures it better)"
                       : "");
    if (std::isnan(r.rock_fraction))
      std::fprintf(stderr, "pack: warning: the central region (one particle size from the wall, floor and top) is "
                   "empty; no rock fraction (more particles or a wider mould)\n");
    if (r.max_penetration > 0.05 || r.max_mould_penetration > 0.05)
      std::fprintf(stderr, "pack: warning: particles overlap by %.1f %% (mould: %.1f %%) of their size; raise "
                   "--contact-stiffness or refine the points\n", 100 * r.max_penetration, 100 * r.max_mould_penetration);
  });
}

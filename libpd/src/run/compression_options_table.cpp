#include "pd/compression_options_table.hpp"

#include <exception>

namespace pd {

namespace {

using O = CompressionOptions;
using Table = OptionTable<O>;

// The order of the entries is the order of /history@run_options: new keys go at the end of
// their group, never between recorded ones, and get a fallback (added_later) for older files.

void add_solver(Table& t) {
  t.real("horizon", "--horizon", [](O& o) -> double& { return o.solver.horizon; }, "m",
         "PD horizon [m] (0: the materials')")
      .in(OptionRange::at_least(0, "0 = the materials' horizon"));
  t.choice<Influence>("influence", "--influence", [](O& o) -> Influence& { return o.solver.influence; },
                      {{"unit", Influence::unit}, {"inverse", Influence::inverse_length}},
                      "influence function: unit (omega = 1) or inverse (delta/|xi|)");
  t.flag("partial_volumes", "--no-partial-volumes", [](O& o) -> bool& { return o.solver.partial_volumes; },
         "count neighbours cut by the horizon in full")
      .unset_by_flag();
  t.choice<SurfaceCorrection>(
      "surface_correction", "--surface-correction",
      [](O& o) -> SurfaceCorrection& { return o.solver.surface_correction; },
      {{"none", SurfaceCorrection::none}, {"affine", SurfaceCorrection::affine}},
      "affine (exact for homogeneous deformation at every point: a cylinder's E within 0.3 % of the material's) or "
      "none (plain LPS, 8 % stiff at the surface, 1.6x faster; docs/solver.md)");
  t.flag("damage", "--no-damage", [](O& o) -> bool& { return o.solver.damage; }, "bonds never break (elastic run)")
      .unset_by_flag();
  t.real("interface_critical_stretch", "--interface-critical-stretch",
         [](O& o) -> double& { return o.solver.interface_critical_stretch; }, "",
         "s_c of rock-cement bonds (< 0: the sample's /sample@interface_critical_stretch, set by cement "
         "--interface-factor; samples without it: the smaller of the two materials')");
  t.real("safety_factor", "--safety-factor", [](O& o) -> double& { return o.solver.safety_factor; }, "",
         "time step = factor x stable estimate (0.5 to compare damage-heavy samples within a few %: at 0.7 "
         "clogs-defects reads 3 % low; docs/solver.md §5)")
      .in({0, false, 1, true, "default 0.7"});
  t.real("time_step", "--time-step", [](O& o) -> double& { return o.solver.time_step; }, "s",
         "explicit time step [s] (0: from the safety factor)")
      .in(OptionRange::at_least(0, "0 = from the safety factor"));
  t.flag("lps_step_limit", "--lps-step-limit", [](O& o) -> bool& { return o.solver.lps_step_limit; },
         "cap the time step also at factor x the LPS stiffness limit of the points of small families (bodies "
         "below the resolution, which the stable estimate misses and which then diverge); slower where it binds "
         "(docs/solver.md)")
      .added_later("0");
  t.choice<Precision>("precision", "--precision", [](O& o) -> Precision& { return o.solver.precision; },
                      {{"single", Precision::single_precision}, {"double", Precision::double_precision}},
                      "bond-loop records: single (double accumulation) or double");
  t.flag("reorder_points", "", [](O& o) -> bool& { return o.solver.reorder_points; }, "");
  t.flag("vectorize", "", [](O& o) -> bool& { return o.solver.vectorize; }, "");
  t.choice<BondStepBound>(
       "bond_step_bound", "--bond-step-bound", [](O& o) -> BondStepBound& { return o.solver.bond_step_bound; },
       {{"estimate", BondStepBound::estimate}, {"measured", BondStepBound::measured}},
       "what bounds the time step for the bonds: estimate (the PD estimate, 2.4-2.8x below the real limit on the "
       "pipelines' samples) or measured (the bonds' highest frequency by Lanczos before the first step: fewer "
       "steps, a different step than the results on record; with damage take --safety-factor 0.5, as UCS moves "
       "near the limit; not with --mass-scaling or --time-step; docs/solver.md)")
      .added_later(std::to_string(static_cast<int>(BondStepBound::estimate)));
  t.count("min_body_points", "--min-body-points", [](O& o) -> std::uint32_t& { return o.solver.min_body_points; },
          "bodies of fewer points keep no bonds (loose grains in contact only): 2-3 point slivers below the "
          "resolution are stiff springs that set the measured step (docs/solver.md; 0 = off)")
      .added_later("0");
}

void add_loading(Table& t) {
  t.real("strain_rate", "--strain-rate", [](O& o) -> double& { return o.strain_rate; }, "1/s",
         "loading strain rate [1/s]; the default is the paper's 0.01/s, the pipelines use 1/s (within 0.5 % of "
         "the UCS of 0.5/s, docs/pipelines.md)")
      .in(OptionRange::positive("the paper: 0.01 1/s"));
  // --platen-friction says which friction it is (pack's --friction is between particles, as
  // --contact-friction here); --friction stays for the scripts that use it.
  t.real("friction", "--platen-friction,--friction", [](O& o) -> double& { return o.friction; }, "",
         "platen-sample Coulomb friction coefficient")
      .in(OptionRange::at_least(0, "the paper: 0.5"));
  t.real("ramp_time", "--ramp-time", [](O& o) -> double& { return o.ramp_time; }, "s",
         "length of the smooth start of the platen speed [s] (< 0: 10 wave transit times)");
  t.real("max_strain", "--max-strain", [](O& o) -> double& { return o.max_strain; }, "",
         "stop at this axial strain [-]")
      .in(OptionRange::positive("e.g. 0.01"));
  t.count("max_steps", "--steps", [](O& o) -> std::uint64_t& { return o.max_steps; },
          "stop after this many steps (0 = no limit)");
  t.real("stop_after_peak", "--stop-after-peak", [](O& o) -> double& { return o.stop_after_peak; }, "",
         "stop after the peak when the stress falls below this fraction of it (0 = never)")
      .in({0, true, 1, false, "0 = never"});
  t.count("history_every", "--history-every", [](O& o) -> std::uint64_t& { return o.history_every; },
          "steps per /history row (0: about 2000 rows)");
  t.count("output_every", "--output-every", [](O& o) -> std::uint64_t& { return o.output_every; },
          "steps per output frame (0: 17-32 frames at equal steps over the steps the run reaches, the interval "
          "doubling from the history's; docs/pdsolve.md). Either way also a frame at the peak row and at the last "
          "step");
  t.flag("bond_filter", "--no-bond-filter", [](O& o) -> bool& { return o.bond_filter; },
         "allow bonds whose segment crosses void (skips the Embree segment test)")
      .unset_by_flag();
  t.flag("use_contact", "--no-contact", [](O& o) -> bool& { return o.use_contact; },
         "no contact between bodies nor repulsion across broken bonds (rigid platens only)")
      .unset_by_flag();
  t.real("confining_pressure", "--confining-pressure", [](O& o) -> double& { return o.confining_pressure; }, "Pa",
         "triaxial: confining pressure p [Pa] on the lateral surface (a follower membrane), ramped up and held "
         "with the platens servo-held at sigma1 = p before the axial loading (0 = uniaxial; docs/pdsolve.md)")
      .in(OptionRange::at_least(0, "0 = uniaxial, e.g. 2e6 for 2 MPa"))
      .added_later("0");
  t.real("confining_ramp_time", "--confining-ramp-time", [](O& o) -> double& { return o.confining_ramp_time; }, "s",
         "triaxial: length of the confining pressure's smooth ramp, then held as long [s] (< 0: 20 wave transit "
         "times)")
      .added_later("-1");
  // Added later: a checkpoint without them ran without a schedule.
  const RateSchedule schedule;
  t.real("fast_factor", "--fast-loading", [](O& o) -> double& { return o.rate_schedule.fast_factor; }, "",
         "rate schedule: load at this multiple of --strain-rate until --slow-at-broken of the bonds are broken, "
         "then slow down to it (1 = no schedule; explicit runs; docs/solver.md)")
      .in(OptionRange::at_least(1, "1 = no schedule, e.g. 4"))
      .added_later(option_number(schedule.fast_factor));
  t.real("slow_at_broken", "--slow-at-broken", [](O& o) -> double& { return o.rate_schedule.slow_at_broken; }, "",
         "rate schedule: the share of the bonds broken that starts the slow-down (at least one bond)")
      .in({0, true, 1, false, "a share of the bonds, default 1e-5"})
      .added_later(option_number(schedule.slow_at_broken));
  t.real("slow_down_time", "--slow-down-time", [](O& o) -> double& { return o.rate_schedule.slow_down_time; }, "s",
         "rate schedule: length of the smooth slow-down [s] (< 0: 4 wave transit times)")
      .added_later(option_number(schedule.slow_down_time));
}

bool with_contact(const O& o) { return o.use_contact; }

void add_contact(Table& t) {
  t.real("contact_stiffness", "--contact-stiffness", [](O& o) -> double& { return o.contact.stiffness; }, "N/m",
         "touch-aware contact stiffness s [N/m] (c = 18 s/(pi delta^4))")
      .in(OptionRange::positive("the paper: 550e6"))
      .checked_when(with_contact);
  t.real("contact_friction", "--contact-friction", [](O& o) -> double& { return o.contact.friction; }, "",
         "Coulomb friction coefficient between bodies")
      .in(OptionRange::at_least(0, "the paper: 0.5"))
      .checked_when(with_contact);
  t.real("contact_damping", "--contact-damping", [](O& o) -> double& { return o.contact.damping_ratio; }, "",
         "contact damping ratio [-]")
      .in({0, true, 1, false, "the paper: 0.05"})
      .checked_when(with_contact);
  t.real("contact_radius", "--contact-radius", [](O& o) -> double& { return o.contact.contact_radius; }, "m",
         "contact neighbourhood radius r_c [m] (0: 1.5 x point spacing; the paper: the horizon, much stiffer and "
         "slower, docs/contact.md)");
  t.real("contact_radius_factor", "", [](O& o) -> double& { return o.contact.contact_radius_factor; }, "", "");
  t.real("contact_skin", "", [](O& o) -> double& { return o.contact.skin; }, "m", "");
  t.flag("contact_repulsion", "", [](O& o) -> bool& { return o.contact.repulsion; }, "");
  t.flag("contact_touch_free_reference", "--keep-initial-overlap",
         [](O& o) -> bool& { return o.contact.touch_free_reference; },
         "points of different bodies closer than touching at the start keep their radii (default: the radii "
         "shrink so the sample starts free of contact, docs/contact.md)")
      .unset_by_flag()
      .added_later("0");
  // Removed later: the indirect distribution (1) is a test's now; pdsolve never offered it.
  t.retired("contact_distribution", "0", "the checkpoint ran the indirect contact distribution, which pdcgm no longer has");
  // Added later: a checkpoint without it ran with the surface-normal direction.
  t.choice<ContactDirection>(
       "contact_direction", "--contact-direction", [](O& o) -> ContactDirection& { return o.contact.direction; },
       {{"centre-line", ContactDirection::centre_line}, {"surface-normal", ContactDirection::surface_normal}},
       "direction of a contact's normal force: centre-line (between the touching points; conservative) or "
       "surface-normal (the paper's eq. 12; can pump energy, docs/contact.md)")
      .added_later(std::to_string(static_cast<int>(ContactDirection::surface_normal)));
  t.real("contact_stiffness_cap", "--contact-stiffness-cap", [](O& o) -> double& { return o.contact.stiffness_cap; },
         "", "cap each contact's stiffness at this multiple of the points' PD bond stiffness, so that stiff contacts "
         "of a small horizon do not cut the time step (0 = no cap; docs/profile.md)")
      .in(OptionRange::at_least(0, "0 = no cap"))
      .checked_when(with_contact)
      .added_later("0");
  // pdsolve measures by default; the struct's (and an older checkpoint's) is the estimate.
  t.choice<ContactStepBound>(
       "contact_step_bound", "--contact-step-bound",
       [](O& o) -> ContactStepBound& { return o.contact.step_bound; },
       {{"estimate", ContactStepBound::estimate}, {"measured", ContactStepBound::measured}},
       "what bounds the time step for the contact: measured (the contacts engaged at each step; the step starts "
       "at the bonds' and is lowered as contacts form) or estimate (fixed, every surface point pressed flat; "
       "1.4-2x smaller). adr always uses the estimate (docs/profile.md)")
      .shown_default("measured")
      .added_later(std::to_string(static_cast<int>(ContactStepBound::estimate)));
}

bool scaled(const O& o) { return o.solver.mass_scaling.enabled; }

// --mass-scaling off | bonds | SECONDS: whether to scale, and the target Δt (0: the bonds').
void parse_mass_scaling(O& o, const std::string& text) {
  MassScaling& ms = o.solver.mass_scaling;
  ms.enabled = text != "off";
  if (text == "off" || text == "bonds") return;
  std::size_t used = 0;
  double target = 0;
  try {
    target = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(target > 0))
    throw geom::InputError("--mass-scaling " + text + ": give off, bonds, or a target time step in seconds (e.g. 1e-7)");
  ms.time_step = target;
}

// Added later as a group: a checkpoint without them ran without mass scaling.
void add_mass_scaling(Table& t) {
  const MassScaling defaults;
  t.parsed("--mass-scaling", parse_mass_scaling, "off",
           "selective mass scaling: off, bonds (the points whose contact and platen springs would cut the step below "
           "the bonds' get the inertia to step at it) or a target step in s; docs/solver.md");
  t.flag("mass_scaling", "", [](O& o) -> bool& { return o.solver.mass_scaling.enabled; }, "").added_later("0");
  t.real("mass_scaling_time_step", "", [](O& o) -> double& { return o.solver.mass_scaling.time_step; }, "s", "")
      .added_later(option_number(defaults.time_step));
  t.real("mass_scaling_max_added", "--max-added-mass",
         [](O& o) -> double& { return o.solver.mass_scaling.max_added_mass; }, "",
         "mass scaling: most mass added, as a share of the sample's (beyond it the step is lowered)")
      .in({0, false, 1, true, "a share of the model's mass; default 0.3"})
      .checked_when(scaled)
      .added_later(option_number(defaults.max_added_mass));
  t.real("mass_scaling_safety", "--mass-scaling-safety",
         [](O& o) -> double& { return o.solver.mass_scaling.safety_factor; }, "",
         "mass scaling: a heavier point steps at this share of its own stable step")
      .in({0, false, 1, true, "default 0.5"})
      .checked_when(scaled)
      .added_later(option_number(defaults.safety_factor));
}

bool quasi_static(const O& o) { return o.integrator == Integrator::adr; }

// Added later as a group: a checkpoint without them ran explicit dynamics (verlet).
void add_relaxation(Table& t) {
  const RelaxationOptions defaults;
  t.choice<Integrator>("integrator", "--integrator", [](O& o) -> Integrator& { return o.integrator; },
                       {{"verlet", Integrator::verlet}, {"adr", Integrator::adr}},
                       "verlet: explicit dynamics at the strain rate; adr: quasi-static load steps relaxed by adaptive "
                       "dynamic relaxation (Kilic & Madenci 2010; docs/solver.md)")
      .added_later(std::to_string(static_cast<int>(Integrator::verlet)));
  t.real("adr_strain_increment", "--adr-strain-increment", [](O& o) -> double& { return o.relaxation.strain_increment; },
         "", "adr: strain per load step [-]")
      .in(OptionRange::positive("default 5e-5"))
      .checked_when(quasi_static)
      .added_later(option_number(defaults.strain_increment));
  t.real("adr_tolerance", "--adr-tolerance", [](O& o) -> double& { return o.relaxation.tolerance; }, "",
         "adr: converged when |residual force| <= this x |internal force| [-]")
      .in(OptionRange::positive("default 1e-4"))
      .checked_when(quasi_static)
      .added_later(option_number(defaults.tolerance));
  t.count("adr_max_iterations", "--adr-max-iterations", [](O& o) -> std::uint64_t& { return o.relaxation.max_iterations; },
          "adr: iterations per relaxation at most")
      .added_later(std::to_string(defaults.max_iterations));
  t.count("adr_max_break_cycles", "--adr-max-break-cycles",
          [](O& o) -> std::uint32_t& { return o.relaxation.max_break_cycles; },
          "adr: relax-break cycles per load step at most")
      .added_later(std::to_string(defaults.max_break_cycles));
  t.real("adr_safety_factor", "", [](O& o) -> double& { return o.relaxation.safety_factor; }, "", "")
      .in({0, false, 1, true, "default 0.7"})
      .checked_when(quasi_static)
      .added_later(option_number(defaults.safety_factor));
  t.flag("adr_break_in_iterations", "--adr-break-in-iterations",
         [](O& o) -> bool& { return o.relaxation.break_in_iterations; },
         "adr: also break bonds inside the relaxation iterations (Kilic & Madenci's scheme)")
      .added_later(defaults.break_in_iterations ? "1" : "0");
}

// Not recorded: a restart may change them.
void add_checkpoints(Table& t) {
  t.text("", "--checkpoint", [](O& o) -> std::string& { return o.checkpoint; },
         "checkpoint file (default: OUTPUT.ckpt.h5)");
  t.count("", "--checkpoint-every", [](O& o) -> std::uint64_t& { return o.checkpoint_every; },
          "steps between checkpoints (0: by time)");
  t.real("", "--checkpoint-minutes", [](O& o) -> double& { return o.checkpoint_minutes; }, "min",
         "wall minutes between checkpoints (0: by steps only)")
      .in(OptionRange::at_least(0, "0 = by steps only"));
  t.flag("", "--keep-checkpoint", [](O& o) -> bool& { return o.keep_checkpoint; },
         "keep the checkpoint after a finished run");
}

Table make_table() {
  Table t;
  add_solver(t);
  add_loading(t);
  add_contact(t);
  add_mass_scaling(t);
  add_relaxation(t);
  add_checkpoints(t);
  return t;
}

}  // namespace

const OptionTable<CompressionOptions>& compression_option_table() {
  static const Table table = make_table();
  return table;
}

}  // namespace pd

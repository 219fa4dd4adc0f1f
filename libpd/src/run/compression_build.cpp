// The build step of a compression run (compression_run_detail.hpp): the simulation, the
// platens, the membrane and the uniaxial test from the model and the options.
#include <algorithm>

#include "compression_run_detail.hpp"
#include "geom/error.hpp"
#include "geom/wall_timer.hpp"
#include "pd/body_platens.hpp"
#include "pd/compression_options_table.hpp"
#include "pd/contact_force.hpp"
#include "pd/extensometer.hpp"
#include "pd/platens.hpp"
#include "pd/solid_bond_filter.hpp"

namespace pd::detail {

using geom::InputError;

namespace {

// What a triaxial run needs: the membrane and the servo run with rigid platens, explicit
// dynamics and one process.
void check_triaxial(const Run& r) {
  const std::string what = "--confining-pressure " + option_number(r.opt.confining_pressure);
  if (r.model.sample->platen_mode != "rigid")
    throw InputError(what + " needs rigid platens: re-run cement with --platens rigid");
  if (r.opt.integrator != Integrator::verlet)
    throw InputError(what + " needs --integrator verlet (the isotropic stage's servo is dynamic)");
  if (r.dist) throw InputError(what + " runs on one process only: run pdsolve without mpirun");
  // The membrane lies on the cylinder about the loading axis; a disc's rim is not one.
  if (r.model.sample->test == "brazilian")
    throw InputError(what + " confines a cylinder loaded along its axis; this sample is a Brazilian disc "
                     "(/sample@test): re-run cement without --test brazilian");
}

}  // namespace

void build(Run& r) {
  const geom::WallTimer timer;
  if (!r.model.sample)
    throw InputError("the file holds no /sample: run cement first (cement --scheme none wraps any body)");
  const SampleInfo& s = *r.model.sample;
  if (s.platen_mode != "rigid" && s.platen_mode != "body")
    throw InputError("the sample's platen mode is '" + s.platen_mode + "': expected rigid or body");
  if (s.platen_mode == "body" && !r.opt.use_contact)
    throw InputError("the sample has PD platen bodies, which load it through the contact: drop "
                     "--no-contact, or re-run cement with --platens rigid");
  // docs/mpi.md: every option runs distributed.
  if (detail::mpi_active())
    r.dist = detail::DistributedRun::create(r.model, r.opt.solver, r.opt.use_contact ? &r.opt.contact : nullptr);
  BondFilter filter;
  if (r.opt.bond_filter) {
    double horizon = r.opt.solver.horizon;
    for (const auto& m : r.model.materials) horizon = std::max(horizon, m.horizon);
    filter = solid_bond_filter(r.model, horizon);
  }
  if (r.dist)
    r.sim = std::make_unique<Simulation>(r.dist->local_model(), r.opt.solver, r.dist->local_filter(filter),
                                         r.dist->subdomain());
  else
    r.sim = std::make_unique<Simulation>(r.model, r.opt.solver, filter);
  std::shared_ptr<ContactForce> contact;
  if (r.opt.use_contact) {
    ContactOptions co = r.opt.contact;
    co.platen_friction = r.opt.friction;
    contact = std::make_shared<ContactForce>(*r.sim, co);
  }
  std::shared_ptr<LoadingBoundary> platens;
  if (r.opt.confining_pressure != 0) check_triaxial(r);
  if (s.platen_mode == "body") {
    BodyPlatenOptions bo = body_platen_options(s);
    // The rate schedule starts fast (RateSchedule); the test slows the boundary down.
    bo.strain_rate = r.opt.rate_schedule.fast_factor * r.opt.strain_rate;
    if (r.opt.ramp_time >= 0) bo.ramp_time = r.opt.ramp_time;
    platens = std::make_shared<BodyPlatens>(*r.sim, bo, contact);
  } else {
    if (contact) r.sim->add_external_force(contact);
    RigidPlatenOptions po = rigid_platen_options(s);
    po.strain_rate = r.opt.rate_schedule.fast_factor * r.opt.strain_rate;
    po.friction = r.opt.friction;
    if (r.opt.ramp_time >= 0) po.ramp_time = r.opt.ramp_time;
    po.isotropic.pressure = r.opt.confining_pressure;
    po.isotropic.ramp_time = r.opt.confining_ramp_time;
    auto rigid = std::make_shared<RigidPlatens>(*r.sim, po);
    if (r.opt.confining_pressure != 0) {
      MembraneOptions mo;
      mo.axis = s.axis;
      mo.pressure = r.opt.confining_pressure;
      mo.ramp_time = rigid->confining_ramp_time();
      mo.radius = 0.5 * s.diameter;
      mo.centre = s.center;
      r.membrane = std::make_shared<Membrane>(*r.sim, mo);
      r.sim->add_external_force(r.membrane);
    }
    platens = rigid;
  }
  r.platens = platens;
  UniaxialOptions uo;
  uo.max_strain = r.opt.max_strain;
  uo.max_steps = r.opt.max_steps;
  uo.stop_after_peak = r.opt.stop_after_peak;
  uo.rate_schedule = r.opt.rate_schedule;
  r.test = std::make_unique<UniaxialTest>(*r.sim, platens, uo);
  // The middle-half strain of the experiment's LVDTs, on every history row (issue #18).
  r.test->set_extensometer(std::make_shared<const Extensometer>(*r.sim, extensometer_options(r.model)));
  const double dt = r.sim->time_step();
  // Steps to reach the maximum strain: the half-cosine ramp lags a constant speed by t_r/2
  // (adr: load steps).
  double steps = (0.5 * platens->ramp_time() + r.opt.max_strain / r.opt.strain_rate) / dt;
  if (r.opt.integrator == Integrator::adr) {
    // Every load step a row (they are few).
    steps = r.opt.max_strain / r.opt.relaxation.strain_increment;
    if (r.opt.history_every == 0) r.opt.history_every = 1;
  } else if (r.opt.max_steps > 0) {
    steps = std::min(steps, static_cast<double>(r.opt.max_steps));
  }
  if (r.opt.history_every == 0)
    r.opt.history_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(steps / 2000));
  // Adaptive frames (output_every 0, kept 0 in the options) start at the history interval:
  // each frame then falls on a /history row, whose strain and stress the report gives it.
  r.frames = FrameSchedule(r.opt.output_every, r.opt.history_every);
  uo.history_every = r.opt.history_every;
  r.test->set_options(uo);
  r.setup_time = timer.seconds();
}

// A row of /history; a triaxial run's has σ₃, q = σ₁ − σ₃, the lateral strain and the
// volumetric strain ε_v = 1 − (1 − ε_a)(1 − ε_r)², the volume change of a cylinder shortened by
// ε_a whose radius shrank by ε_r (compression > 0).

}  // namespace pd::detail

// The Simulation's setup (DESIGN §3.1–3.3): the constructor as its steps, each checked or
// derived from the model once; the state they leave is u = v = a = 0.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "parallel.hpp"
#include "pd/lps.hpp"
#include "pd/morton_order.hpp"
#include "pd/simulation.hpp"
#include "pd/surface_correction.hpp"
#include "simulation_detail.hpp"
#include "simulation_records.hpp"

namespace pd {

namespace {

using detail::num;

// #B 1 for the bodies of fewer than min_points points over the whole run (a distributed run
// counts its owned points and sums over the ranks); empty when none is, or min_points is 0.
std::vector<std::uint8_t> loose_bodies(std::span<const int> body, std::size_t bodies, std::uint32_t min_points,
                                       Subdomain* subdomain) {
  if (min_points == 0) return {};
  std::vector<double> count(bodies, 0.0);
  const std::span<const std::uint8_t> owned = subdomain ? subdomain->owned() : std::span<const std::uint8_t>{};
  for (std::size_t i = 0; i < body.size(); ++i)
    if (owned.empty() || owned[i]) count[static_cast<std::size_t>(body[i])] += 1;
  if (subdomain) {
    const std::vector<double> all = subdomain->all_gather(count);
    std::fill(count.begin(), count.end(), 0.0);
    for (std::size_t k = 0; k < all.size(); ++k) count[k % bodies] += all[k];
  }
  std::vector<std::uint8_t> loose(bodies, 0);
  bool any = false;
  for (std::size_t b = 0; b < bodies; ++b) {
    loose[b] = count[b] > 0 && count[b] < min_points;
    any = any || loose[b];
  }
  return any ? loose : std::vector<std::uint8_t>{};
}

// The checks of the model's size and of the options (Simulation's @throws).
void check_input(const Model& model, const SolverOptions& opt, const Subdomain* subdomain) {
  model.check("pdsolve input");
  const std::size_t N = model.points.size();
  if (subdomain && (subdomain->owned().size() != N || subdomain->global_index().size() != N))
    throw std::invalid_argument("Simulation: the subdomain does not describe the model's points");
  if (N == 0) throw geom::InputError("pdsolve input: the model has no points");
  if (!(opt.safety_factor > 0 && opt.safety_factor <= 1))
    throw geom::InputError("solver: safety factor " + num(opt.safety_factor) +
                           " must be in (0, 1] (default 0.7)");
  if (!(opt.time_step >= 0) || !std::isfinite(opt.time_step))
    throw geom::InputError("solver: time step " + num(opt.time_step) +
                           " s must be ≥ 0 and finite (0 = stable estimate)");
  const MassScaling& ms = opt.mass_scaling;
  if (ms.enabled) {
    if (!(ms.time_step >= 0) || !std::isfinite(ms.time_step))
      throw geom::InputError("solver: mass-scaling target " + num(ms.time_step) +
                             " s must be ≥ 0 and finite (0 = safety × the bonds' stable step)");
    if (!(ms.safety_factor > 0 && ms.safety_factor <= 1))
      throw geom::InputError("solver: the mass-scaled points' safety factor " + num(ms.safety_factor) +
                             " must be in (0, 1] (default 0.5)");
    if (!(ms.max_added_mass > 0 && ms.max_added_mass <= 1))
      throw geom::InputError("solver: the cap on the added mass " + num(ms.max_added_mass) +
                             " must be in (0, 1] (a share of the model's mass; default 0.3)");
    if (opt.time_step > 0)
      throw geom::InputError("solver: mass scaling sets Δt from its target; give the target as the "
                             "mass-scaling time step instead of an explicit time step");
  }
  if (opt.bond_step_bound == BondStepBound::measured) {
    if (ms.enabled)
      throw geom::InputError("solver: the measured bond step bound does not combine with mass scaling (which "
                             "scales the masses against the estimate); drop one of the two");
    if (opt.time_step > 0)
      throw geom::InputError("solver: an explicit time step leaves nothing to measure; drop the time step or "
                             "the measured bond step bound");
  }
  if (!std::isfinite(opt.interface_critical_stretch))
    throw geom::InputError("solver: interface critical stretch must be finite (< 0 = the "
                           "sample's, else the smaller of the two materials')");
  if (!(opt.horizon >= 0) || !std::isfinite(opt.horizon))
    throw geom::InputError("solver: horizon " + num(opt.horizon) +
                           " m must be ≥ 0 and finite (0 = the materials' horizon)");
}

// The options of the run: the sample's interface rule (cement --interface-factor) unless the
// run gives its own.
SolverOptions run_options(const Model& model, SolverOptions opt) {
  if (opt.interface_critical_stretch < 0 && model.sample && model.sample->interface_critical_stretch >= 0)
    opt.interface_critical_stretch = model.sample->interface_critical_stretch;
  return opt;
}

// δ of the run: the common horizon of the bodies' materials [m].
// @throws geom::InputError if they differ
double common_horizon(const Model& model) {
  double horizon = 0;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const Material& m = model.materials[model.bodies.material[b]];
    if (horizon == 0) horizon = m.horizon;
    if (std::abs(m.horizon - horizon) > 1e-12 * horizon)
      throw geom::InputError("pdsolve input: materials have different horizons (" + num(horizon) +
                             " m and " + num(m.horizon) + " m for '" + m.name +
                             "'); the solver uses one horizon: make them equal or set it explicitly");
  }
  return horizon;
}

// The model's points and their materials' constants in the internal order: Morton-sorted
// with `reorder`, else the model's (a subdomain's points come in the global internal order
// already). m is left zero.
SolverPoints internal_points(const Model& model, bool reorder) {
  const std::size_t N = model.points.size();
  const auto& mp = model.points;
  std::vector<std::uint32_t> order(N);
  if (reorder) {
    order = morton_order(mp.x);
  } else {
    std::iota(order.begin(), order.end(), 0u);
  }
  SolverPoints P;
  P.input_index = order;
  const auto resize = [](std::size_t n, auto&... arrays) { (arrays.resize(n), ...); };
  resize(3 * N, P.x, P.normal);
  resize(N, P.volume, P.radius, P.spacing, P.body, P.surface, P.material, P.density, P.youngs_modulus,
         P.bulk_modulus, P.shear_modulus);
  P.weighted_volume.assign(N, 0.0);
  for (std::size_t k = 0; k < N; ++k) {
    const std::size_t i = order[k];
    for (int c = 0; c < 3; ++c) {
      P.x[3 * k + c] = mp.x[3 * i + c];
      P.normal[3 * k + c] = mp.normal[3 * i + c];
    }
    P.surface[k] = mp.surface[i];
    P.volume[k] = mp.volume[i];
    P.radius[k] = mp.radius[i];
    P.spacing[k] = std::cbrt(mp.volume[i]);
    P.body[k] = mp.body[i];
    P.material[k] = model.bodies.material[mp.body[i]];
    const Material& m = model.materials[P.material[k]];
    P.density[k] = m.density;
    P.youngs_modulus[k] = m.youngs_modulus;
    P.bulk_modulus[k] = m.bulk_modulus();
    P.shear_modulus[k] = m.shear_modulus();
  }
  return P;
}

// Weighted volume m of each point (DESIGN §3.1: computed, not analytic), over all its bonds
// [m⁵].
std::vector<double> weighted_volumes(const Bonds& bonds) {
  const std::size_t N = bonds.points();
  std::vector<double> weighted_volume(N, 0.0);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    double m = 0;
    for (std::uint64_t k = bonds.offset[i]; k < bonds.offset[i + 1]; ++k)
      m += lps::weighted_volume_term(bonds.weight[k], bonds.xi_len[k]);
    weighted_volume[i] = m;
  }
  return weighted_volume;
}

// #3 the records' origin: the centre of the bounding box of x (#N×3) [m], or the
// subdomain's (the whole model's), so that single precision resolves positions to ~1e-7 of
// the model size.
std::vector<double> record_centre(std::span<const double> x, const Subdomain* subdomain) {
  const std::size_t N = x.size() / 3;
  std::vector<double> centre(3, 0.0);
  for (int c = 0; c < 3; ++c) {
    double lo = x[c], hi = x[c];
    for (std::size_t i = 0; i < N; ++i) {
      lo = std::min(lo, x[3 * i + c]);
      hi = std::max(hi, x[3 * i + c]);
    }
    centre[c] = subdomain ? subdomain->centre()[c] : 0.5 * (lo + hi);
  }
  return centre;
}

}  // namespace

Simulation::~Simulation() = default;

Simulation::Simulation(const Model& model, const SolverOptions& opt, const BondFilter& allow_bond,
                       std::shared_ptr<Subdomain> subdomain)
    : options_(opt), subdomain_(std::move(subdomain)), records_(std::make_unique<Records>()) {
  check_input(model, opt, subdomain_.get());
  options_ = run_options(model, opt);
  body_kind_.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b) body_kind_[b] = static_cast<BodyKind>(model.bodies.kind[b]);
  horizon_ = opt.horizon == 0 ? common_horizon(model) : opt.horizon;
  points_ = internal_points(model, opt.reorder_points && !subdomain_);
  step_control_.reset_inertia(points_.density);
  build_bond_rows(model, allow_bond);
  // Bond types (DESIGN §3.2, §3.3) and their critical stretches.
  critical_stretch_ =
      detail::assign_bond_types(bonds_, points_.body, points_.material, body_kind_, model.materials, options_);
  min_critical_stretch_ = std::numeric_limits<double>::infinity();
  for (std::size_t t = 1; t < critical_stretch_.size(); ++t)
    min_critical_stretch_ = std::min(min_critical_stretch_, critical_stretch_[t]);
  points_.weighted_volume = weighted_volumes(bonds_);
  // A ghost's m needs its whole family: its owner's.
  if (subdomain_) subdomain_->update_ghosts(points_.weighted_volume.data(), sizeof(double), sizeof(double));
  setup_surface_correction();
  centre_ = record_centre(points_.x, subdomain_.get());
  setup_records();

  const std::size_t N = points_.size();
  state_.u.assign(3 * N, 0.0);
  state_.v.assign(3 * N, 0.0);
  state_.a.assign(3 * N, 0.0);
  f_internal_.assign(3 * N, 0.0);
  f_external_.assign(3 * N, 0.0);
  theta_.assign(N, 0.0);
  topology_hash_ = detail::topology_hash(points_.input_index, bonds_, opt, critical_stretch_);
}

void Simulation::build_bond_rows(const Model& model, const BondFilter& allow_bond) {
  // Bonds (DESIGN §3.3); the caller's veto sees model indices.
  const SolverPoints& P = points_;
  const std::vector<std::uint32_t>& order = P.input_index;
  std::vector<int> pairs;
  if (model.sample) pairs = model.sample->bondable_pairs;
  BondInput in{P.x, P.volume, P.body, body_kind_, pairs};
  BondOptions bo;
  bo.horizon = horizon_;
  bo.partial_volumes = options_.partial_volumes;
  bo.influence = options_.influence;
  const std::vector<std::uint8_t> loose = loose_bodies(P.body, body_kind_.size(), options_.min_body_points,
                                                      subdomain_.get());
  BondFilter veto;
  if (allow_bond || !loose.empty())
    veto = [&](std::size_t i, std::size_t j) {
      if (!loose.empty() && (loose[P.body[i]] || loose[P.body[j]])) return false;
      if (!allow_bond) return true;
      const std::size_t a = order[i], b = order[j];
      return allow_bond(std::min(a, b), std::max(a, b));
    };
  bonds_ = build_bonds(in, bo, veto);
  if (subdomain_) {
    // Ghost rows are dropped: the owners compute the ghosts' state (subdomain.hpp).
    Bonds kept = owned_rows(bonds_, subdomain_->owned());
    if (subdomain_->keeps_ghost_rows()) ghost_rows_ = GhostRows(bonds_, subdomain_->owned(), kept);
    bonds_ = std::move(kept);
  }
}

void Simulation::setup_surface_correction() {
  const std::size_t N = points_.size();
  const SolverPoints& P = points_;
  stable_bulk_modulus_ = P.bulk_modulus;
  if (options_.surface_correction == SurfaceCorrection::affine) {
    // Over the local rows: an owned row is the serial one (same neighbours, |ξ|, weights and
    // double positions), so P⁻¹, the mode and κ are the serial run's; a ghost's empty row
    // leaves it in plain LPS here and takes its owner's below.
    AffineLps a = affine_lps_setup(P.x, bonds_, P.weighted_volume);
    for (std::size_t i = 0; i < N; ++i) stable_bulk_modulus_[i] *= a.stiffness_factor[i];
    affine_lps_mode_ = std::move(a.lps_mode);
    affine_p_inv_ = std::move(a.p_inv);
    if (subdomain_) {
      // A ghost's setup is its owner's, as its m is. The bond passes never read it (a ghost
      // takes its owner's force coefficients every step, which carry the owner's choice of
      // fit or plain LPS), but every per-point constant of a ghost is then its owner's.
      subdomain_->update_ghosts(affine_lps_mode_.data(), 1, 1);
      subdomain_->update_ghosts(affine_p_inv_.data(), 21 * sizeof(double), 21 * sizeof(double));
      subdomain_->update_ghosts(stable_bulk_modulus_.data(), sizeof(double), sizeof(double));
    }
  }
  strain_.assign(6 * N, 0.0);
}

void Simulation::setup_records() {
  const std::size_t N = points_.size();
  const SolverPoints& P = points_;
  // Positions relative to centre_ (record_centre).
  records_->visit(options_, [&](auto& rec, auto& coef) {
    rec.resize(N);
    coef.resize(N);
    for (std::size_t i = 0; i < N; ++i) {
      using Real = std::decay_t<decltype(rec[i].x[0])>;
      rec[i] = {};
      coef[i] = {};
      for (int c = 0; c < 3; ++c) rec[i].x[c] = static_cast<Real>(P.x[3 * i + c] - centre_[c]);
    }
  });
}

}  // namespace pd

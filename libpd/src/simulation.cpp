#include "pd/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

#include "geom/error.hpp"
#include "lps_kernel.hpp"
#include "pd/damage.hpp"
#include "pd/lps.hpp"
#include "pd/morton_order.hpp"
#include "pd/stable_time_step.hpp"
#include "pd/surface_correction.hpp"


#include "parallel.hpp"
#include "format_number.hpp"
#include "simulation_detail.hpp"

namespace pd {

struct Simulation::Records {
  std::vector<detail::PointRecord<float>> single;
  std::vector<detail::PointRecord<double>> dbl;
  std::vector<detail::LpsCoefficients<float>> lps_single;
  std::vector<detail::LpsCoefficients<double>> lps_double;
  std::vector<detail::AffineCoefficients<float>> affine_single;
  std::vector<detail::AffineCoefficients<double>> affine_double;

  // Calls f(records, coefficients) with the arrays in use.
  template <class F>
  void visit(const SolverOptions& o, F&& f) {
    const bool single_precision = o.precision == Precision::single_precision;
    if (o.surface_correction == SurfaceCorrection::affine) {
      if (single_precision) return f(single, affine_single);
      return f(dbl, affine_double);
    }
    if (single_precision) return f(single, lps_single);
    f(dbl, lps_double);
  }
};

namespace {

using detail::num;
using detail::ordered_sum;

// Σ ½ ρ V |v|² in the fixed order of ordered_sum. One function for the serial run and for
// rank 0 of a distributed one: the same code, so the same rounding and FMA contraction.
double kinetic_energy_sum(std::span<const double> density, std::span<const double> volume,
                          std::span<const double> velocity) {
  const double* v = velocity.data();
  return ordered_sum(volume.size(), [&](std::size_t i) {
    const double v2 = v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2];
    return 0.5 * density[i] * volume[i] * v2;
  });
}

// Σ V W in the fixed order of ordered_sum (as kinetic_energy_sum: one function for both).
double volume_weighted_sum(std::span<const double> volume, std::span<const double> W) {
  return ordered_sum(W.size(), [&](std::size_t i) { return volume[i] * W[i]; });
}

// Adds the wall time since its construction to a phase timer when it goes out of scope.
class PhaseTimer {
 public:
  explicit PhaseTimer(double& total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

Simulation::~Simulation() = default;

Simulation::Simulation(const Model& model, const SolverOptions& opt, const BondFilter& allow_bond,
                       std::shared_ptr<Subdomain> subdomain)
    : options_(opt), subdomain_(std::move(subdomain)), records_(std::make_unique<Records>()) {
  model.check("pdsolve input");
  const std::size_t N = model.points.size();
  if (subdomain_ && (subdomain_->owned().size() != N || subdomain_->global_index().size() != N))
    throw std::invalid_argument("Simulation: the subdomain does not describe the model's points");
  const std::size_t B = model.bodies.size();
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
  if (!std::isfinite(opt.interface_critical_stretch))
    throw geom::InputError("solver: interface critical stretch must be finite (< 0 = the "
                           "sample's, else the smaller of the two materials')");
  // The sample's interface rule (cement --interface-factor) unless the run gives its own.
  if (options_.interface_critical_stretch < 0 && model.sample && model.sample->interface_critical_stretch >= 0)
    options_.interface_critical_stretch = model.sample->interface_critical_stretch;
  if (!(opt.horizon >= 0) || !std::isfinite(opt.horizon))
    throw geom::InputError("solver: horizon " + num(opt.horizon) +
                           " m must be ≥ 0 and finite (0 = the materials' horizon)");

  // Materials of the bodies; one horizon for the run.
  body_kind_.resize(B);
  for (std::size_t b = 0; b < B; ++b) {
    body_kind_[b] = static_cast<BodyKind>(model.bodies.kind[b]);
  }
  horizon_ = opt.horizon;
  if (horizon_ == 0) {
    for (std::size_t b = 0; b < B; ++b) {
      const Material& m = model.materials[model.bodies.material[b]];
      if (horizon_ == 0) horizon_ = m.horizon;
      if (std::abs(m.horizon - horizon_) > 1e-12 * horizon_)
        throw geom::InputError("pdsolve input: materials have different horizons (" + num(horizon_) +
                               " m and " + num(m.horizon) + " m for '" + m.name +
                               "'); the solver uses one horizon: make them equal or set it explicitly");
    }
  }

  // Internal point order.
  const auto& mp = model.points;
  std::vector<std::uint32_t> order(N);
  // A subdomain's points come in the global internal order already.
  if (opt.reorder_points && !subdomain_) {
    order = morton_order(mp.x);
  } else {
    std::iota(order.begin(), order.end(), 0u);
  }
  auto& P = points_;
  P.input_index = order;
  P.x.resize(3 * N);
  P.volume.resize(N);
  P.radius.resize(N);
  P.spacing.resize(N);
  P.body.resize(N);
  P.surface.resize(N);
  P.normal.resize(3 * N);
  P.material.resize(N);
  P.density.resize(N);
  P.youngs_modulus.resize(N);
  P.bulk_modulus.resize(N);
  P.shear_modulus.resize(N);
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
  inertia_ = P.density;

  // Bonds (DESIGN §3.3); the caller's veto sees model indices.
  std::vector<int> pairs;
  if (model.sample) pairs = model.sample->bondable_pairs;
  BondInput in{P.x, P.volume, P.body, body_kind_, pairs};
  BondOptions bo;
  bo.horizon = horizon_;
  bo.partial_volumes = opt.partial_volumes;
  bo.influence = opt.influence;
  BondFilter veto;
  if (allow_bond)
    veto = [&](std::size_t i, std::size_t j) {
      const std::size_t a = order[i], b = order[j];
      return allow_bond(std::min(a, b), std::max(a, b));
    };
  bonds_ = build_bonds(in, bo, veto);
  if (subdomain_) {
    // Ghost rows are dropped: the owners compute the ghosts' state (subdomain.hpp).
    const auto owned = subdomain_->owned();
    Bonds kept;
    kept.offset.assign(N + 1, 0);
    kept.intact_count.assign(N, 0);
    for (std::size_t i = 0; i < N; ++i) {
      const std::uint64_t len = owned[i] ? bonds_.offset[i + 1] - bonds_.offset[i] : 0;
      kept.offset[i + 1] = kept.offset[i] + len;
      kept.intact_count[i] = static_cast<std::uint32_t>(len);
    }
    if (subdomain_->keeps_ghost_rows()) {
      // The ghosts' rows among the local points: the contact asks them whether two points
      // are bonded (ContactFamilies); build_bonds leaves them ascending and intact.
      ghost_rows_.offset.assign(N + 1, 0);
      ghost_rows_.intact_count.assign(N, 0);
      for (std::size_t i = 0; i < N; ++i) {
        const std::uint64_t len = owned[i] ? 0 : bonds_.offset[i + 1] - bonds_.offset[i];
        ghost_rows_.offset[i + 1] = ghost_rows_.offset[i] + len;
        ghost_rows_.intact_count[i] = static_cast<std::uint32_t>(len);
        if (len)
          ghost_rows_.neighbor.insert(ghost_rows_.neighbor.end(),
                                      bonds_.neighbor.begin() + static_cast<std::ptrdiff_t>(bonds_.offset[i]),
                                      bonds_.neighbor.begin() + static_cast<std::ptrdiff_t>(bonds_.offset[i + 1]));
      }
      exposed_.assign(N, 0);
    }
    kept.neighbor.resize(kept.offset[N]);
    kept.xi_len.resize(kept.offset[N]);
    kept.weight.resize(kept.offset[N]);
    kept.type.assign(kept.offset[N], 1);
    for (std::size_t i = 0; i < N; ++i) {
      if (!owned[i]) continue;
      const auto from = static_cast<std::ptrdiff_t>(bonds_.offset[i]);
      const auto to = static_cast<std::ptrdiff_t>(kept.offset[i]);
      const auto len = static_cast<std::ptrdiff_t>(kept.offset[i + 1] - kept.offset[i]);
      std::copy_n(bonds_.neighbor.begin() + from, len, kept.neighbor.begin() + to);
      std::copy_n(bonds_.xi_len.begin() + from, len, kept.xi_len.begin() + to);
      std::copy_n(bonds_.weight.begin() + from, len, kept.weight.begin() + to);
    }
    bonds_ = std::move(kept);
    if (subdomain_->keeps_ghost_rows()) synced_intact_ = bonds_.intact_count;
  }

  // Bond types (DESIGN §3.2, §3.3) and their critical stretches.
  critical_stretch_ = detail::assign_bond_types(bonds_, P.body, P.material, body_kind_, model.materials, options_);
  const double inf = std::numeric_limits<double>::infinity();
  min_critical_stretch_ = inf;
  for (std::size_t t = 1; t < critical_stretch_.size(); ++t)
    min_critical_stretch_ = std::min(min_critical_stretch_, critical_stretch_[t]);

  // Weighted volume m (DESIGN §3.1: computed, not analytic), over all bonds.
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    double m = 0;
    for (std::uint64_t k = bonds_.offset[i]; k < bonds_.offset[i + 1]; ++k)
      m += lps::weighted_volume_term(bonds_.weight[k], bonds_.xi_len[k]);
    P.weighted_volume[i] = m;
  }
  // A ghost's m needs its whole family: its owner's.
  if (subdomain_) subdomain_->update_ghosts(P.weighted_volume.data(), sizeof(double), sizeof(double));
  stable_bulk_modulus_ = P.bulk_modulus;
  if (opt.surface_correction == SurfaceCorrection::affine) {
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

  // Records: positions relative to the centre of the bounding box, so that single precision
  // resolves them to ~1e-7 of the model size.
  centre_.assign(3, 0.0);
  for (int c = 0; c < 3; ++c) {
    double lo = P.x[c], hi = P.x[c];
    for (std::size_t i = 0; i < N; ++i) {
      lo = std::min(lo, P.x[3 * i + c]);
      hi = std::max(hi, P.x[3 * i + c]);
    }
    centre_[c] = subdomain_ ? subdomain_->centre()[c] : 0.5 * (lo + hi);
  }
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

  state_.u.assign(3 * N, 0.0);
  state_.v.assign(3 * N, 0.0);
  state_.a.assign(3 * N, 0.0);
  f_internal_.assign(3 * N, 0.0);
  f_external_.assign(3 * N, 0.0);
  theta_.assign(N, 0.0);

  topology_hash_ = detail::topology_hash(P.input_index, bonds_, opt, critical_stretch_);
}

void Simulation::add_external_force(std::shared_ptr<ExternalForce> force) {
  if (dt_fixed_)
    throw std::logic_error("Simulation::add_external_force: external forces must be added before "
                           "the time step is fixed (first step, time_step(), restore())");
  forces_.push_back(std::move(force));
  times_.external.push_back(0.0);
  forces_current_ = false;
}

void Simulation::add_prescribed_motion(std::shared_ptr<const PrescribedMotion> motion) {
  for (std::uint32_t i : motion->points())
    if (i >= points_.size())
      throw geom::InputError("prescribed motion: point " + std::to_string(i) + " of " +
                             std::to_string(points_.size()));
  motions_.push_back(std::move(motion));
}

void Simulation::impose_motion(double t0, double t1, double dt) {
  double* u = state_.u.data();
  double* v = state_.v.data();
  records_->visit(options_, [&](auto& rec, auto&) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
    for (const auto& m : motions_) {
      const auto d0 = m->displacement(t0), d1 = m->displacement(t1);
      for (std::uint32_t i : m->points())
        for (int c = 0; c < 3; ++c) {
          u[3 * i + c] = d1[c];
          // The half-step velocity the drift implies: (u(t1) − u(t0))/Δt.
          v[3 * i + c] = (d1[c] - d0[c]) / dt;
          rec[i].u[c] = static_cast<Real>(d1[c]);
        }
    }
  });
}

void Simulation::finalize_time_step() {
  if (dt_fixed_) return;
  const std::size_t N = points_.size();
  std::vector<double> kappa(N, 0.0);
  for (const auto& f : forces_) f->add_stiffness(*this, kappa);
  const std::vector<double> k_bonds =
      pd::bond_stiffness_density(bonds_, stable_bulk_modulus_, horizon_, options_.influence);
  stable_dt_ = pd::stable_time_step(points_.density, k_bonds, kappa);
  stable_dt_bonds_ = pd::stable_time_step(points_.density, k_bonds);
  // A ghost's estimate (no bonds) is above its owner's: the global minimum is the serial one.
  if (subdomain_) {
    stable_dt_ = subdomain_->min(stable_dt_);
    stable_dt_bonds_ = subdomain_->min(stable_dt_bonds_);
  }
  dt_adaptive_ = false;
  if (options_.time_step == 0)
    for (const auto& f : forces_) dt_adaptive_ = dt_adaptive_ || f->bounds_step_when_engaged();
  if (dt_adaptive_) {
    k_static_.resize(N);
    for (std::size_t i = 0; i < N; ++i) k_static_[i] = k_bonds[i] + kappa[i];
    kappa_engaged_.assign(N, 0.0);
  }
  if (options_.mass_scaling.enabled) {
    // The static springs of each point: the engaged bound's k_static_ where there is one.
    std::vector<double> k_static;
    if (!dt_adaptive_) {
      k_static.resize(N);
      for (std::size_t i = 0; i < N; ++i) k_static[i] = k_bonds[i] + kappa[i];
    }
    dt_ = scale_static_masses(dt_adaptive_ ? k_static_ : k_static);
  } else {
    dt_ = options_.time_step > 0 ? options_.time_step : options_.safety_factor * stable_dt_;
  }
  kappa_external_ = std::move(kappa);
  if (!(dt_ > 0) || !std::isfinite(dt_))
    throw geom::InputError("solver: no finite stable time step (no point has bonds or "
                           "external stiffness); give the time step explicitly");
  dt_initial_ = dt_;
  dt_fixed_ = true;
}

double Simulation::scale_static_masses(std::span<const double> k_static) {
  const MassScaling& ms = options_.mass_scaling;
  const double safety = options_.safety_factor;
  const double target = ms.time_step > 0 ? ms.time_step : safety * stable_dt_bonds_;
  if (!(target > 0) || !std::isfinite(target))
    throw geom::InputError("mass scaling: no finite target step (no point has bonds); give the "
                           "mass-scaling time step explicitly");
  const SolverPoints& P = points_;
  mass_cap_ = ms.max_added_mass * model_mass();
  // DESIGN §3.5 solved for ρ: a point that needs it (safety · sqrt(2ρ/k) < Δt) gets
  // s_m · sqrt(2ρ'/k) = Δt, s_m the scaled points' own safety factor.
  const double tau2 = (target / safety) * (target / safety);
  const double tau2_scaled = (target / scaled_safety()) * (target / scaled_safety());
  mass_added_ = 0;
  std::size_t scaled = 0;
  // (distributed: the owned points, then the mass added summed in the global point order on
  // rank 0, and the ghosts take their owners' inertia)
  const std::span<const std::uint8_t> owned = subdomain_ ? subdomain_->owned() : std::span<const std::uint8_t>{};
  std::vector<double> added(subdomain_ ? P.size() : 0, 0.0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!owned.empty() && !owned[i]) continue;
    if (!(0.5 * k_static[i] * tau2 > inertia_[i])) continue;
    const double need = 0.5 * k_static[i] * tau2_scaled;
    const double dm = (need - inertia_[i]) * P.volume[i];
    if (subdomain_)
      added[i] = dm;
    else
      mass_added_ += dm;
    inertia_[i] = need;
    ++scaled;
  }
  if (subdomain_) {
    Subdomain& sub = *subdomain_;
    const std::vector<double> all = sub.gather_owned(added, 1);
    for (double dm : all)
      if (dm != 0) mass_added_ += dm;
    sub.broadcast({&mass_added_, 1});
    scaled = static_cast<std::size_t>(sub.sum(scaled));
    sub.update_ghosts(inertia_.data(), sizeof(double), sizeof(double));
  }
  if (mass_added_ > mass_cap_)
    throw geom::InputError("mass scaling: a step of " + num(target) + " s needs " + std::to_string(scaled) +
                           " points " + num(100.0 * mass_added_ / model_mass()) +
                           " % heavier in all (the cap is " + num(100.0 * ms.max_added_mass) +
                           " %); give a smaller target or a higher cap" +
                           (dt_adaptive_ ? std::string()
                                         : std::string(" (a contact's static estimate takes every surface point "
                                                       "as pressed: the measured contact step bound scales only "
                                                       "the points in touch)")));
  return target;
}

double Simulation::scaled_safety() const {
  return std::min(options_.safety_factor, options_.mass_scaling.safety_factor);
}

double Simulation::model_mass() const {
  const SolverPoints& P = points_;
  if (!subdomain_) return ordered_sum(P.size(), [&](std::size_t i) { return P.density[i] * P.volume[i]; });
  // The serial sum on rank 0, over the gathered arrays.
  gather_constants();
  const std::vector<double>& rho = gathered_density_;
  const std::vector<double>& V = gathered_volume_;
  double total = subdomain_->rank() == 0 ? ordered_sum(rho.size(), [&](std::size_t i) { return rho[i] * V[i]; }) : 0.0;
  subdomain_->broadcast({&total, 1});
  return total;
}

std::size_t Simulation::mass_scaled_points() const {
  const std::span<const std::uint8_t> owned = subdomain_ ? subdomain_->owned() : std::span<const std::uint8_t>{};
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (owned.empty() || owned[i]) n += inertia_[i] > points_.density[i] ? 1 : 0;
  return static_cast<std::size_t>(subdomain_ ? subdomain_->sum(n) : n);
}

double Simulation::engaged_step_limit(bool scale) {
  engaged_points_.clear();
  for (const auto& f : forces_)
    if (f->bounds_step_when_engaged()) f->add_engaged_stiffness(*this, kappa_engaged_, engaged_points_);
  const double tau = dt_ / options_.safety_factor;
  const double tau_scaled = dt_ / scaled_safety();
  // min is exact in any order; the engaged κ goes back to zero for the next step.
  double limit = std::numeric_limits<double>::infinity();
  // A ghost's κ holds only the contacts known here: its owner bounds it.
  const std::span<const std::uint8_t> owned = subdomain_ ? subdomain_->owned() : std::span<const std::uint8_t>{};
  std::vector<double> heavier;  // points that need more inertia: (index, ρ' needed, mass added, bound)
  for (std::uint32_t i : engaged_points_) {
    const double k = k_static_[i] + kappa_engaged_[i];
    kappa_engaged_[i] = 0;
    if (!(k > 0) || (!owned.empty() && !owned[i])) continue;
    const double bound = std::sqrt(2.0 * inertia_[i] / k);
    if (!scale) {
      limit = std::min(limit, bound);
      continue;
    }
    // ½kτ² ≤ ρ': the point steps stably at Δt. Only the points the cap keeps light bound it.
    if (!(0.5 * k * tau * tau > inertia_[i])) continue;
    const double need = 0.5 * k * tau_scaled * tau_scaled;
    const double index = subdomain_ ? subdomain_->global_index()[i] : i;
    heavier.insert(heavier.end(), {index, need, (need - inertia_[i]) * points_.volume[i], bound});
  }
  if (scale) limit = std::min(limit, spend_mass_cap(heavier));
  return subdomain_ ? subdomain_->min(limit) : limit;
}

double Simulation::spend_mass_cap(std::vector<double> heavier) {
  constexpr std::size_t kRow = 4;
  // The cap is spent in ascending point order (global under MPI: every rank sees every
  // candidate and replays the same decisions), whatever the thread or rank count.
  if (subdomain_) heavier = subdomain_->all_gather(heavier);
  std::vector<std::size_t> order(heavier.size() / kRow);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return heavier[kRow * a] < heavier[kRow * b]; });
  double limit = std::numeric_limits<double>::infinity();
  for (std::size_t r : order) {
    const double* row = &heavier[kRow * r];
    if (!(mass_added_ + row[2] <= mass_cap_)) {
      limit = std::min(limit, row[3]);
      continue;
    }
    mass_added_ += row[2];
    const std::int64_t i = subdomain_ ? subdomain_->local_index(static_cast<std::uint32_t>(row[0]))
                                      : static_cast<std::int64_t>(row[0]);
    if (i < 0) continue;  // not a point of this rank
    // The point keeps its momentum ρ'V v; a = f/ρ' follows the new inertia (a ghost as its owner).
    const double keep = inertia_[static_cast<std::size_t>(i)] / row[1];
    for (std::size_t c = 3 * static_cast<std::size_t>(i); c < 3 * static_cast<std::size_t>(i) + 3; ++c) {
      state_.v[c] *= keep;
      state_.a[c] *= keep;
    }
    inertia_[static_cast<std::size_t>(i)] = row[1];
  }
  return limit;
}

void Simulation::adapt_time_step() {
  if (!dt_adaptive_) return;
  const double dt = options_.safety_factor * engaged_step_limit(options_.mass_scaling.enabled);
  if (!(dt < dt_)) return;
  time_base_ = state_.time;
  step_base_ = state_.step;
  dt_ = dt;
  ++dt_changes_;
}

double Simulation::time_step() {
  finalize_time_step();
  return dt_;
}

double Simulation::initial_time_step() {
  finalize_time_step();
  return dt_initial_;
}

double Simulation::stable_time_step() {
  finalize_time_step();
  return stable_dt_;
}

double Simulation::bonds_only_time_step() {
  finalize_time_step();
  return stable_dt_bonds_;
}

bool Simulation::uses_affine_fit(std::size_t i) const {
  return options_.surface_correction == SurfaceCorrection::affine && !affine_lps_mode_[i] &&
         bonds_.intact_count[i] == bonds_.offset[i + 1] - bonds_.offset[i];
}

void Simulation::pack_displacements() {
  const std::size_t N = points_.size();
  records_->visit(options_, [&](auto& rec, auto&) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (int c = 0; c < 3; ++c) rec[i].u[c] = static_cast<Real>(state_.u[3 * i + c]);
  });
}

void Simulation::evaluate(double time, double dt, bool allow_breaking, bool pack) {
  const SolverPoints& P = points_;
  if (pack) pack_displacements();
  detail::BreakRule rule;
  rule.enabled = options_.damage && allow_breaking;
  rule.min_critical_stretch = min_critical_stretch_;
  rule.critical_stretch = critical_stretch_.data();
  const bool vec = options_.vectorize;
  records_->visit(options_, [&](auto& rec, auto& coef) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
    {
      PhaseTimer timer(times_.bond_pass1);
      if constexpr (requires { coef[0].t[0]; }) {
        detail::moment_pass(rec.data(), bonds_, rule, [&](std::size_t i, const double* M) {
          const double m = P.weighted_volume[i];
          double* E = &strain_[6 * i];
          double t[6];
          const auto c = lps::force_coefficients(P.bulk_modulus[i], P.shear_modulus[i],
                                                 lps::dilatation(M[0] + M[1] + M[2], m), m);
          if (uses_affine_fit(i)) {
            affine_lps_point_state(&affine_p_inv_[21 * i], M, P.bulk_modulus[i], P.shear_modulus[i],
                                   c.b, E, t);
            theta_[i] = E[0] + E[1] + E[2];
          } else {
            // Plain LPS (T = a I): surface_correction.hpp.
            theta_[i] = lps::dilatation(M[0] + M[1] + M[2], m);
            for (int q = 0; q < 6; ++q) {
              t[q] = q < 3 ? c.a : 0.0;
              E[q] = q < 3 ? theta_[i] / 3.0 : 0.0;
            }
          }
          for (int q = 0; q < 6; ++q) coef[i].t[q] = static_cast<Real>(t[q]);
          coef[i].b = static_cast<Real>(c.b);
        }, vec);
      } else {
        detail::dilatation_pass(rec.data(), bonds_, rule, [&](std::size_t i, const double* sum) {
          theta_[i] = lps::dilatation(sum[0], P.weighted_volume[i]);
          const auto c = lps::force_coefficients(P.bulk_modulus[i], P.shear_modulus[i], theta_[i],
                                                 P.weighted_volume[i]);
          coef[i].a = static_cast<Real>(c.a);
          coef[i].b = static_cast<Real>(c.b);
        }, vec);
      }
    }
    // Ghosts' coefficients come from their owners (their rows are empty here): a, b in
    // plain LPS; T and b in the affine model, computed over the owner's full row, so they
    // carry its choice between the fit and plain LPS (uses_affine_fit) as well.
    if (subdomain_) subdomain_->update_ghosts(coef.data(), sizeof(coef[0]), sizeof(coef[0]));
    PhaseTimer timer(times_.bond_pass2);
    detail::force_pass(rec.data(), coef.data(), bonds_, f_internal_, vec);
  });
  // The contact reads this step's breaks, the ghosts' too.
  if (!exposed_.empty()) sync_ghost_rows();

  std::fill(f_external_.begin(), f_external_.end(), 0.0);
  for (std::size_t k = 0; k < forces_.size(); ++k) {
    PhaseTimer timer(times_.external[k]);
    forces_[k]->add_forces(*this, ForceEvaluation{time, dt}, f_external_);
  }
  forces_current_ = true;
}

void Simulation::update_acceleration() {
  const std::size_t N = points_.size();
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
      state_.a[k] = (f_internal_[k] + f_external_[k]) / inertia_[i];
  // A ghost then integrates exactly as its owner does.
  if (subdomain_) subdomain_->update_ghosts(state_.a.data(), 3 * sizeof(double), 3 * sizeof(double));
}

void Simulation::compute_forces() {
  evaluate(state_.time, 0.0, true, true);
  update_acceleration();
}

void Simulation::step() {
  finalize_time_step();
  if (!forces_current_) compute_forces();
  adapt_time_step();
  const double dt = dt_;
  const std::size_t N = points_.size();
  double* u = state_.u.data();
  double* v = state_.v.data();
  double* a = state_.a.data();
  std::optional<PhaseTimer> timer(std::in_place, times_.integration);
  // Kick, drift and the records' displacements in one sweep (one barrier).
  records_->visit(options_, [&](auto& rec, auto&) {
    using Real = std::decay_t<decltype(rec[0].x[0])>;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
        v[k] += 0.5 * dt * a[k];
        u[k] += dt * v[k];
        rec[i].u[k - 3 * i] = static_cast<Real>(u[k]);
      }
  });
  const double t0 = state_.time;
  state_.step += 1;
  // t from the step count since Δt last changed, not accumulated (no drift of t over a
  // run; a restart reproduces it exactly).
  state_.time = time_base_ + static_cast<double>(state_.step - step_base_) * dt;
  if (!motions_.empty()) impose_motion(t0, state_.time, dt);
  timer.reset();
  evaluate(state_.time, dt, true, false);
  timer.emplace(times_.integration);
  if (subdomain_) {
    update_acceleration();
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t k = 0; k < 3 * N; ++k) v[k] += 0.5 * dt * a[k];
  } else {
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
        a[k] = (f_internal_[k] + f_external_[k]) / inertia_[i];
        v[k] += 0.5 * dt * a[k];
      }
  }
  for (const auto& m : motions_) {
    const auto vel = m->velocity(state_.time);
    for (std::uint32_t i : m->points())
      for (int c = 0; c < 3; ++c) v[3 * i + c] = vel[c];
  }
}

std::size_t Simulation::break_bonds(double time) {
  finalize_time_step();
  const std::size_t before = broken_bonds();
  evaluate(time, 0.0, true, true);
  update_acceleration();
  return broken_bonds() - before;
}

RelaxationResult Simulation::relax(double time, const RelaxationOptions& o) {
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    throw geom::InputError("relaxation: tolerance " + num(o.tolerance) + " must be positive (default 1e-4)");
  if (!(o.safety_factor > 0 && o.safety_factor <= 1))
    throw geom::InputError("relaxation: safety factor " + num(o.safety_factor) + " must be in (0, 1] (default 0.7)");
  if (!std::isfinite(time)) throw geom::InputError("relaxation: the loading time must be finite");
  finalize_time_step();
  if (options_.mass_scaling.enabled)
    throw geom::InputError("relaxation: mass scaling is for the explicit integrator (dynamic relaxation "
                           "has a fictitious density of its own); leave it out with adr");
  if (dt_adaptive_)
    throw geom::InputError("relaxation: the measured contact step bound leaves the contact out of the "
                           "fictitious density; use the estimate with dynamic relaxation");
  const std::size_t N = points_.size();
  const SolverPoints& P = points_;
  double* u = state_.u.data();
  double* v = state_.v.data();
  // Fictitious density from the stable-step stiffness of the bonds intact now.
  std::vector<double> lambda =
      bond_stiffness_density(bonds_, stable_bulk_modulus_, horizon_, options_.influence);
  const double scale = 1.0 / (2.0 * o.safety_factor * o.safety_factor);
  for (std::size_t i = 0; i < N; ++i) lambda[i] = (lambda[i] + kappa_external_[i]) * scale;
  // A ghost's row is its owner's: so are its λ and, each iteration, its residual force.
  if (subdomain_) subdomain_->update_ghosts(lambda.data(), sizeof(double), sizeof(double));
  // Prescribed points sit at their motion's displacement at `time`, at rest; points without
  // any stiffness (λ = 0) stay where they are.
  std::vector<std::uint8_t> held(N, 0);
  for (std::size_t i = 0; i < N; ++i) held[i] = lambda[i] > 0 ? 0 : 1;
  std::fill(state_.v.begin(), state_.v.end(), 0.0);
  for (const auto& m : motions_) {
    const auto d = m->displacement(time);
    for (std::uint32_t i : m->points()) {
      held[i] = 1;
      for (int c = 0; c < 3; ++c) u[3 * i + c] = d[c];
    }
  }
  state_.time = time;
  evaluate(time, 0.0, false, true);

  std::vector<double> F(3 * N), F_prev(3 * N, 0.0);
  RelaxationResult res;
  for (std::uint64_t n = 0;; ++n) {
    // Residual force density F (zero at held points) and the convergence measure.
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) F[k] = held[i] ? 0.0 : f_internal_[k] + f_external_[k];
    if (subdomain_) subdomain_->update_ghosts(F.data(), 3 * sizeof(double), 3 * sizeof(double));
    // The iteration's four sums (the residual's two, the Rayleigh quotient's two), each in the
    // point order (distributed: the terms gathered on rank 0 in the global order).
    auto term = [&](std::size_t i, int which) {
      const double V = P.volume[i];
      switch (which) {
        case 0:
          return V * V * (F[3 * i] * F[3 * i] + F[3 * i + 1] * F[3 * i + 1] + F[3 * i + 2] * F[3 * i + 2]);
        case 1: {
          if (held[i]) return 0.0;
          const double* f = &f_internal_[3 * i];
          return V * V * (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        }
        case 2: {
          double s = 0;
          for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
            if (v[k] != 0) s += u[k] * u[k] * (-(F[k] - F_prev[k]) / (lambda[i] * v[k]));
          return s;
        }
        default:
          return u[3 * i] * u[3 * i] + u[3 * i + 1] * u[3 * i + 1] + u[3 * i + 2] * u[3 * i + 2];
      }
    };
    double sums[4] = {0, 0, 0, 0};
    const int nsums = n > 0 ? 4 : 2;
    if (!subdomain_) {
      for (int w = 0; w < nsums; ++w) sums[w] = ordered_sum(N, [&](std::size_t i) { return term(i, w); });
    } else {
      std::vector<double> terms(4 * N, 0.0);
      for (std::size_t i = 0; i < N; ++i)
        for (int w = 0; w < nsums; ++w) terms[4 * i + static_cast<std::size_t>(w)] = term(i, w);
      const std::vector<double> all = subdomain_->gather_owned(terms, 4);
      if (subdomain_->rank() == 0)
        for (int w = 0; w < nsums; ++w)
          sums[w] = ordered_sum(all.size() / 4, [&](std::size_t i) { return all[4 * i + static_cast<std::size_t>(w)]; });
      subdomain_->broadcast(sums);
    }
    const double r2 = sums[0], f2 = sums[1];
    res.residual = f2 > 0 ? std::sqrt(r2 / f2) : (r2 > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    if (res.residual <= o.tolerance) {
      res.converged = true;
      break;
    }
    if (n == o.max_iterations) break;
    {
      PhaseTimer timer(times_.integration);
      // Damping from the local Rayleigh quotient (Kilic & Madenci 2010, eqs. 20–21): only the
      // components that moved in the last iteration enter ¹K.
      double c = 0;
      if (n > 0) {
        const double num_k = sums[2], den = sums[3];
        if (num_k > 0 && den > 0) c = std::min(1.9, 2.0 * std::sqrt(num_k / den));
      }
      const bool first = n == 0;
      records_->visit(options_, [&](auto& rec, auto&) {
        using Real = std::decay_t<decltype(rec[0].x[0])>;
  #pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
        for (std::size_t i = 0; i < N; ++i) {
          if (held[i]) continue;
          for (std::size_t k = 3 * i; k < 3 * i + 3; ++k) {
            v[k] = first ? F[k] / (2.0 * lambda[i]) : ((2.0 - c) * v[k] + 2.0 * F[k] / lambda[i]) / (2.0 + c);
            u[k] += v[k];
            rec[i].u[k - 3 * i] = static_cast<Real>(u[k]);
          }
        }
      });
      F.swap(F_prev);
      state_.step += 1;
      res.iterations += 1;
    }
    evaluate(time, 1.0, o.break_in_iterations && options_.damage, false);
  }
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
      state_.a[k] = (f_internal_[k] + f_external_[k]) / inertia_[i];
  if (subdomain_) subdomain_->update_ghosts(state_.a.data(), 3 * sizeof(double), 3 * sizeof(double));
  return res;
}

void Simulation::gather_constants() const {
  if (constants_gathered_) return;  // the same on every rank: each joins the gathers once
  gathered_density_ = subdomain_->gather_owned(points_.density, 1);
  gathered_volume_ = subdomain_->gather_owned(points_.volume, 1);
  constants_gathered_ = true;
}

double Simulation::kinetic_energy() const {
  const auto& P = points_;
  if (!subdomain_) return kinetic_energy_sum(inertia_, P.volume, state_.v);
  // The serial sum on rank 0, by the same function over the gathered arrays.
  Subdomain& sub = *subdomain_;
  gather_constants();
  const std::vector<double> v = sub.gather_owned(state_.v, 3);
  // ρ', which mass scaling changes during the run.
  const std::vector<double> rho = options_.mass_scaling.enabled ? sub.gather_owned(inertia_, 1) : gathered_density_;
  double total = sub.rank() == 0 ? kinetic_energy_sum(rho, gathered_volume_, v) : 0.0;
  sub.broadcast({&total, 1});
  return total;
}

std::vector<double> Simulation::strain_energy_density() {
  if (!forces_current_) compute_forces();
  const std::size_t N = points_.size();
  const SolverPoints& P = points_;
  PhaseTimer timer(times_.energy);
  std::vector<double> res(N, 0.0);
  const bool affine = options_.surface_correction == SurfaceCorrection::affine;
  records_->visit(options_, [&](auto& rec, auto& coef) {
    if constexpr (requires { coef[0].t[0]; })
      detail::affine_residual_pass(rec.data(), bonds_, strain_, res, options_.vectorize);
    else
      detail::lps_residual_pass(rec.data(), bonds_, theta_, res, options_.vectorize);
  });
  std::vector<double> W(N);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    const double K = P.bulk_modulus[i], G = P.shear_modulus[i];
    const double b = lps::force_coefficients(K, G, 0.0, P.weighted_volume[i]).b;
    W[i] = affine && uses_affine_fit(i) ? affine_lps_energy_density(&strain_[6 * i], K, G, b, res[i])
                                        : lps::energy_density(K, theta_[i], b, res[i]);
  }
  return W;
}

double Simulation::elastic_energy() {
  const std::vector<double> W = strain_energy_density();
  if (!subdomain_) return volume_weighted_sum(points_.volume, W);
  Subdomain& sub = *subdomain_;
  gather_constants();
  const std::vector<double> W_all = sub.gather_owned(W, 1);
  double total = sub.rank() == 0 ? volume_weighted_sum(gathered_volume_, W_all) : 0.0;
  sub.broadcast({&total, 1});
  return total;
}

std::vector<double> Simulation::damage() const {
  return point_damage(bonds_, options_.influence, horizon_);
}

std::size_t Simulation::broken_bonds() const {
  if (!subdomain_) return broken_bond_count(bonds_);
  // Directed bonds of the owned rows (ghost rows are empty), summed over the ranks.
  std::uint64_t directed = 0;
  for (std::size_t i = 0; i < bonds_.points(); ++i)
    directed += bonds_.offset[i + 1] - bonds_.offset[i] - bonds_.intact_count[i];
  return static_cast<std::size_t>(subdomain_->sum(directed) / 2);
}

void Simulation::set_displacement(std::span<const double> u) {
  if (u.size() != state_.u.size())
    throw geom::InputError("set_displacement: " + std::to_string(u.size() / 3) + " rows for " +
                           std::to_string(points_.size()) + " points");
  for (std::size_t k = 0; k < points_.size(); ++k)
    for (int c = 0; c < 3; ++c) state_.u[3 * k + c] = u[3 * points_.input_index[k] + c];
  forces_current_ = false;
}

void Simulation::set_velocity(std::span<const double> v) {
  if (v.size() != state_.v.size())
    throw geom::InputError("set_velocity: " + std::to_string(v.size() / 3) + " rows for " +
                           std::to_string(points_.size()) + " points");
  for (std::size_t k = 0; k < points_.size(); ++k)
    for (int c = 0; c < 3; ++c) state_.v[3 * k + c] = v[3 * points_.input_index[k] + c];
  forces_current_ = false;
}

std::vector<double> Simulation::to_input_order(std::span<const double> internal, int components) const {
  const std::size_t N = points_.size();
  const auto nc = static_cast<std::size_t>(components);
  if (internal.size() != N * nc)
    throw std::invalid_argument("to_input_order: array size does not match points × components");
  std::vector<double> out(internal.size());
  for (std::size_t k = 0; k < N; ++k)
    for (std::size_t c = 0; c < nc; ++c) out[points_.input_index[k] * nc + c] = internal[k * nc + c];
  return out;
}

void Simulation::sync_ghost_rows() {
  Subdomain& sub = *subdomain_;
  const auto gi = sub.global_index();
  // To each neighbour, per shared point whose row lost bonds since the last sync: its global
  // index, the number of its broken bonds, their neighbours' global indices (all of them:
  // the receiver applies what it has not yet).
  std::vector<std::vector<double>> out(sub.peers());
  for (std::size_t p = 0; p < out.size(); ++p)
    for (std::uint32_t i : sub.shared_with(p)) {
      if (bonds_.intact_count[i] == synced_intact_[i]) continue;
      const std::uint64_t split = bonds_.offset[i] + bonds_.intact_count[i], end = bonds_.offset[i + 1];
      out[p].push_back(gi[i]);
      out[p].push_back(static_cast<double>(end - split));
      for (std::uint64_t e = split; e < end; ++e) out[p].push_back(gi[bonds_.neighbor[e]]);
    }
  const auto owned = sub.owned();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!owned[i]) continue;
    synced_intact_[i] = bonds_.intact_count[i];
    exposed_[i] = bonds_.intact_count[i] < bonds_.offset[i + 1] - bonds_.offset[i] ? 1 : 0;
  }
  for (const std::vector<double>& in : sub.exchange(out))
    for (std::size_t r = 0; r < in.size();) {
      const std::int64_t k = sub.local_index(static_cast<std::uint32_t>(in[r]));
      const auto broken = static_cast<std::size_t>(in[r + 1]);
      if (k < 0 || owned[static_cast<std::size_t>(k)])
        throw std::logic_error("Simulation: a neighbour sent the bonds of a point that is not a ghost here");
      exposed_[static_cast<std::size_t>(k)] = 1;
      const std::uint64_t begin = ghost_rows_.offset[k];
      std::uint32_t* nb = ghost_rows_.neighbor.data() + begin;
      std::uint32_t& intact = ghost_rows_.intact_count[static_cast<std::size_t>(k)];
      const auto len = static_cast<std::uint32_t>(ghost_rows_.offset[k + 1] - begin);
      for (std::size_t q = 0; q < broken; ++q) {
        const std::int64_t j = sub.local_index(static_cast<std::uint32_t>(in[r + 2 + q]));
        if (j < 0) continue;  // beyond this rank's points: never asked
        std::uint32_t* at = std::lower_bound(nb, nb + intact, static_cast<std::uint32_t>(j));
        if (at == nb + intact || *at != static_cast<std::uint32_t>(j)) continue;  // broken already
        // Intact part stays ascending, the broken part too.
        std::rotate(at, at + 1, nb + intact);
        --intact;
        std::sort(nb + intact, nb + len);
      }
      r += 2 + broken;
    }
}

void Simulation::reset_ghost_rows() {
  for (std::size_t i = 0; i < ghost_rows_.points(); ++i) {
    const std::uint64_t b = ghost_rows_.offset[i], e = ghost_rows_.offset[i + 1];
    std::sort(ghost_rows_.neighbor.begin() + static_cast<std::ptrdiff_t>(b),
              ghost_rows_.neighbor.begin() + static_cast<std::ptrdiff_t>(e));
    ghost_rows_.intact_count[i] = static_cast<std::uint32_t>(e - b);
  }
  std::fill(exposed_.begin(), exposed_.end(), 0);
  // Every owned row counts as changed: the next sync sends all its broken bonds.
  for (std::size_t i = 0; i < synced_intact_.size(); ++i)
    synced_intact_[i] = static_cast<std::uint32_t>(bonds_.offset[i + 1] - bonds_.offset[i]);
}

SolverSnapshot Simulation::snapshot() const {
  SolverSnapshot s;
  s.state = state_;
  s.time_step = dt_;
  s.time_base = time_base_;
  s.step_base = step_base_;
  if (options_.mass_scaling.enabled) {
    s.inertia = inertia_;
    s.added_mass = mass_added_;
  }
  s.topology_hash = topology_hash_;
  s.intact.resize(bonds_.size());
  // Rows hold intact (ascending j) then broken (ascending j); merge back to ascending j.
  for (std::size_t i = 0; i < bonds_.points(); ++i) {
    const std::uint64_t begin = bonds_.offset[i], split = begin + bonds_.intact_count[i],
                        end = bonds_.offset[i + 1];
    std::uint64_t p = begin, q = split, out = begin;
    while (p < split || q < end) {
      const bool take_intact = q == end || (p < split && bonds_.neighbor[p] < bonds_.neighbor[q]);
      s.intact[out++] = take_intact ? 1 : 0;
      (take_intact ? p : q)++;
    }
  }
  for (const auto& f : forces_) {
    const std::span<double> h = f->history();
    s.force_history.emplace_back(h.begin(), h.end());
  }
  return s;
}

void Simulation::restore(const SolverSnapshot& s) {
  finalize_time_step();
  const std::size_t N = points_.size();
  if (s.topology_hash != topology_hash_ || s.intact.size() != bonds_.size())
    throw geom::InputError("restart: the checkpoint's bonds do not match this model and options "
                           "(restart with the same sample file and solver options)");
  if (s.state.u.size() != 3 * N || s.state.v.size() != 3 * N || s.state.a.size() != 3 * N)
    throw geom::InputError("restart: the checkpoint holds " + std::to_string(s.state.u.size() / 3) +
                           " points, the model " + std::to_string(N));
  if (dt_adaptive_) {
    // The checkpoint's Δt was lowered from this run's first one by the contacts of its past.
    if (!(s.time_step > 0 && s.time_step <= dt_initial_) || s.step_base > s.state.step)
      throw geom::InputError("restart: the checkpoint's time step " + num(s.time_step) + " s is not in (0, " +
                             num(dt_initial_) + "] s, this run's first step (same options and external forces "
                             "needed)");
  } else if (std::memcmp(&s.time_step, &dt_, sizeof dt_) != 0 || s.step_base != 0 || s.time_base != 0)
    throw geom::InputError("restart: the checkpoint's time step " + num(s.time_step) +
                           " s differs from this run's " + num(dt_) +
                           " s (same options and external forces needed)");
  if (s.inertia.size() != (options_.mass_scaling.enabled ? N : 0))
    throw geom::InputError(std::string("restart: the checkpoint ") +
                           (s.inertia.empty() ? "has no mass-scaled inertia, this run scales masses"
                                              : "has mass-scaled inertia, this run does not scale masses") +
                           " (same options needed)");
  if (s.force_history.size() != forces_.size())
    throw geom::InputError("restart: the checkpoint has " + std::to_string(s.force_history.size()) +
                           " external-force histories, the run " + std::to_string(forces_.size()));
  for (std::size_t f = 0; f < forces_.size(); ++f)
    if (forces_[f]->history().size() != s.force_history[f].size())
      throw geom::InputError("restart: external force " + std::to_string(f) +
                             " has a history of a different size in the checkpoint");

  // Back to the reference order (ascending j, all intact), then break what the checkpoint
  // says is broken: break_bonds_in_row gives the canonical order.
  std::vector<std::uint32_t> none;
  for (std::size_t i = 0; i < N; ++i) {
    bonds_.intact_count[i] = 0;
    detail::break_bonds_in_row(bonds_, i, none);  // all "broken": sorted ascending
    bonds_.intact_count[i] = static_cast<std::uint32_t>(bonds_.offset[i + 1] - bonds_.offset[i]);
  }
  std::vector<std::uint32_t> broken;
  for (std::size_t i = 0; i < N; ++i) {
    broken.clear();
    for (std::uint64_t k = bonds_.offset[i]; k < bonds_.offset[i + 1]; ++k)
      if (!s.intact[k]) broken.push_back(static_cast<std::uint32_t>(k - bonds_.offset[i]));
    if (!broken.empty()) detail::break_bonds_in_row(bonds_, i, broken);
  }
  if (!exposed_.empty()) reset_ghost_rows();
  state_ = s.state;
  dt_ = s.time_step;
  time_base_ = s.time_base;
  step_base_ = s.step_base;
  if (!s.inertia.empty()) {
    inertia_ = s.inertia;
    mass_added_ = s.added_mass;
  }
  for (std::size_t f = 0; f < forces_.size(); ++f) {
    const std::span<double> h = forces_[f]->history();
    std::copy(s.force_history[f].begin(), s.force_history[f].end(), h.begin());
  }
  // θ, the records and the external forces' readings follow from the state; the
  // acceleration is the checkpoint's own, bit for bit.
  evaluate(state_.time, 0.0, false, true);
  forces_current_ = true;
}

}  // namespace pd

#pragma once
/// @file simulation.hpp
/// Explicit ordinary state-based PD (LPS, DESIGN.md §3.1–3.3, 3.5): points, bonds, state and
/// velocity-Verlet steps. No I/O; every array of the state is accessible so that a checkpoint
/// can save and restore it exactly.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "pd/bonds.hpp"
#include "pd/dynamic_relaxation.hpp"
#include "pd/external_force.hpp"
#include "pd/ghost_rows.hpp"
#include "pd/influence.hpp"
#include "pd/model.hpp"
#include "pd/prescribed_motion.hpp"
#include "pd/subdomain.hpp"
#include "pd/time_step_control.hpp"

namespace pd {

/// Floating-point type of the per-point records the bond loops read (positions,
/// displacements, force coefficients). The state (u, v, a), m and all energies are double in
/// both cases; the per-bond arrays are float in both.
enum class Precision { single_precision, double_precision };

/// What bounds Δt for the bonds (DESIGN §3.5, docs/solver.md §5).
enum class BondStepBound {
  /// the PD estimate min_i sqrt(2ρ_i/Σ_j V'_j c_b/|ξ|) (Silling & Askari 2005), with K × κ_i
  /// at the affine model's points: 2.4–2.8× below the measured limit on the pipelines' samples
  estimate,
  /// 2/ω_max of the bonds' linear stiffness at the reference state, ω_max² the largest
  /// eigenvalue of M⁻¹K by the Lanczos iteration (pd/lanczos.hpp; 10–30 force evaluations
  /// before the first step), combined with the external springs' κ_i/ρ_i by Weyl's inequality
  measured,
};

/// PD surface-effect correction (DESIGN §3.1).
enum class SurfaceCorrection {
  none,    ///< plain LPS with numerically computed m
  /// the affine-consistent LPS of surface_correction.hpp: exact for homogeneous deformations
  /// at every point (elastic-cylinder E +0.24 % instead of +6 % at h = 2.5 mm, δ = 3h; see
  /// docs/solver.md), at about 1.5× the cost per bond
  affine,
};

/// Selective mass scaling (docs/solver.md §5): the points whose external springs (contact,
/// platen penalty) would hold Δt below a target get the inertia ρ' > ρ that lets them step at
/// it, ρ' = ½ (k + κ) (Δt/s_m)² (DESIGN §3.5 solved for ρ, with the scaled points' own safety
/// factor s_m). The bonds and the masses of all other points are untouched; a quasi-static run
/// then takes the bonds' step instead of the contacts'. The points are scaled once before the
/// first step (the static springs: bonds, platens, the contact estimate) and, with the
/// measured contact bound, at each step for the contacts that engaged a point beyond its step
/// at the last evaluation (its momentum ρ'V v is kept). Past the cap on
/// the added mass, Δt is lowered as without scaling.
struct MassScaling {
  bool enabled = false;
  /// Target Δt [s]; 0: safety × the bonds-only stable step (Simulation::bonds_only_time_step)
  double time_step = 0;
  /// s_m: a scaled point steps at this share of its own stable step (≤ the solver's safety
  /// factor). Below the solver's 0.7 on purpose: at 0.7, an undamped frictional impact of two
  /// balls at 1 m/s gained 18 % kinetic energy; at 0.5 it keeps it to 0.2 % (docs/solver.md §5)
  double safety_factor = 0.5;
  /// Most mass added, as a share of the model's Σ ρV, in (0, 1]: the target must not need
  /// more before the first step (an InputError then); later engagements beyond it lower Δt.
  /// The 210k-point cemented sample took 27 % to its post-peak stop, with its stress–strain
  /// curve within 0.3 % of the unscaled run's from 0.12 to 0.54 σ_c (docs/solver.md §5)
  double max_added_mass = 0.3;
};

struct SolverOptions {
  /// δ [m]; 0: the common horizon of the materials of all bodies (an error if they differ).
  double horizon = 0;
  Influence influence = Influence::unit;  ///< ω (DESIGN §3.1)
  bool partial_volumes = true;            ///< DESIGN §3.1, see BondOptions
  /// affine: the bond-based LPS of DESIGN §3.1 with the shape-tensor correction, exact for a
  /// homogeneous deformation at every point, so a cylinder's E is the material's within 0.3 %
  /// where plain LPS reads it 8 % stiff (docs/validation.md §1); none: plain LPS, 1.6× faster.
  SurfaceCorrection surface_correction = SurfaceCorrection::affine;
  bool damage = true;  ///< false: no bond ever breaks (--no-damage)
  /// s_c of rock–cement bonds; < 0: the sample's /sample@interface_critical_stretch, and for a
  /// sample without one the smaller s_c of the two materials (DESIGN §3.3), where a material
  /// s_c of 0 means unbreakable.
  double interface_critical_stretch = -1;
  double safety_factor = 0.7;  ///< Δt = safety × stable estimate (DESIGN §3.5), in (0, 1]
  double time_step = 0;        ///< Δt [s] given explicitly; 0: the safety × stable estimate
  /// true: an automatic Δt is also capped at safety × the LPS diagonal's limit
  /// (lps_diagonal_stiffness.hpp), which binds on bodies below the resolution. Off by default:
  /// in 23 of the campaign's 51 samples a 3-point rock piece of 0.05 h³ would lower Δt by 11 %
  /// (docs/solver.md); the run reports the points it would bind either way.
  bool lps_step_limit = false;
  MassScaling mass_scaling;    ///< off by default
  Precision precision = Precision::single_precision;
  bool reorder_points = true;  ///< Morton-sort the points internally (outputs keep input order)
  bool vectorize = true;       ///< false: scalar bond loops (reference for the SIMD ones)
  /// estimate (the default: the results on record) or measured (2.4–2.8× larger steps on the
  /// pipelines' samples; not with mass scaling or an explicit time step)
  BondStepBound bond_step_bound = BondStepBound::estimate;
  /// Bodies of fewer points keep no bonds (their points are loose grains, in contact only):
  /// a body of 2–3 points below the resolution (a cement sliver, a rock corner cut off) is a
  /// stiff spring that sets the measured step of the whole sample (4 points of the 225k
  /// sample of docs/profile.md: 3.4× on its measured step). 0: every body keeps its bonds.
  std::uint32_t min_body_points = 0;
};

/// The points in the simulation's internal order (see Simulation::input_index).
struct SolverPoints {
  std::vector<double> x;                ///< #N×3 reference positions [m]
  std::vector<double> volume;           ///< #N V [m³]
  std::vector<double> radius;           ///< #N r [m]
  std::vector<double> spacing;          ///< #N h = V^(1/3) [m]
  std::vector<int> body;                ///< #N body index (Model's)
  std::vector<std::uint8_t> surface;    ///< #N 1 on the body surface (Model's /points/surface)
  std::vector<double> normal;           ///< #N×3 outward unit normal, zero inside (Model's)
  std::vector<int> material;            ///< #N material index (Model's)
  std::vector<double> density;          ///< #N ρ [kg/m³]
  std::vector<double> youngs_modulus;   ///< #N E of the material [Pa]
  std::vector<double> bulk_modulus;     ///< #N K [Pa]
  std::vector<double> shear_modulus;    ///< #N G [Pa]
  std::vector<double> weighted_volume;  ///< #N m [m⁵]
  std::vector<std::uint32_t> input_index;  ///< #N index of the point in the Model
  std::size_t size() const { return volume.size(); }
};

/// Time-dependent state, internal point order. Together with the intact flags and the
/// external forces' histories it determines the rest of the run (SolverSnapshot).
struct SolverState {
  std::uint64_t step = 0;     ///< steps taken
  /// t = time_base + (step − step_base) · Δt [s]: the step count times Δt while Δt is fixed
  double time = 0;
  std::vector<double> u;      ///< #N×3 displacement [m]
  std::vector<double> v;      ///< #N×3 velocity [m/s]
  std::vector<double> a;      ///< #N×3 acceleration at u [m/s²]
};

/// Everything needed to continue a run bit for bit (the checkpoint of DESIGN §2). Valid
/// only for a Simulation built from the same model with the same options and external forces
/// added in the same order; restore() checks this through `topology_hash` and `time_step`.
struct SolverSnapshot {
  SolverState state;
  /// #bonds 1 intact, 0 broken, in the canonical order of the unbroken bonds (row i =
  /// point i in internal order, neighbours ascending): the order build_bonds produced.
  std::vector<std::uint8_t> intact;
  std::vector<std::vector<double>> force_history;  ///< ExternalForce::history() of each force
  double time_step = 0;                            ///< Δt [s] of the next step
  /// Where Δt last changed (a contact's measured bound): t and the step count then; 0, 0
  /// while Δt has kept its first value.
  double time_base = 0;
  std::uint64_t step_base = 0;
  /// #N inertia ρ' [kg/m³] of a mass-scaled run (SolverOptions::mass_scaling); empty without
  std::vector<double> inertia;
  double added_mass = 0;  ///< Σ (ρ' − ρ) V [kg] as the run accumulated it
  /// of the point order, the reference bonds (with |ξ|, weights, types and their s_c) and the
  /// model options (precision, surface correction, damage, vectorisation)
  std::uint64_t topology_hash = 0;
};

/// Wall time spent in each phase of the simulation's work so far [s] (for profiles: the run
/// summary reports them, docs/profile.md). Not part of the state: a restore does not set it.
struct PhaseTimes {
  /// pass 1 of the bond loop: extensions, bond breaking (DESIGN §3.2), θ and coefficients
  double bond_pass1 = 0;
  double bond_pass2 = 0;   ///< pass 2: the internal force density (DESIGN §3.1), with the energy residual on the energy schedule
  double energy = 0;       ///< separate strain-energy passes (elastic_energy off the energy schedule)
  double integration = 0;  ///< kicks, drift, records' displacements, prescribed motions
  std::vector<double> external;  ///< add_forces of each external force, in the order added
};

class Simulation {
 public:
  /// Sets up points (internal Morton order), bonds (DESIGN §3.3), bond types and critical
  /// stretches (§3.2), m, K, G and the optional surface correction; u = v = a = 0.
  /// @param[in] model       points, bodies, materials; model.sample->bondable_pairs if present
  /// @param[in] options     solver options
  /// @param[in] allow_bond  optional veto on candidate bonds between model points i < j
  ///                        (thread-safe), e.g. a "segment stays in the solid" query
  /// @param[in] subdomain   this rank's share of a distributed run (docs/mpi.md), or empty:
  ///                        `model` then holds the owned points and their ghosts in ascending
  ///                        global internal order (kept: no reordering), ghost rows stay
  ///                        empty, ghosts take m (and the affine model's setup), the force
  ///                        coefficients and a from their owners, and the sums (energies,
  ///                        broken bonds, Δt) span all ranks
  /// @throws geom::InputError for an inconsistent model or bad parameters (NaN, E ≤ 0,
  ///         ν ∉ (−1, 0.5), ρ ≤ 0, s_c < 0, a horizon not above the point spacing, …)
  Simulation(const Model& model, const SolverOptions& options = {}, const BondFilter& allow_bond = {},
             std::shared_ptr<Subdomain> subdomain = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Adds a force evaluated every step (contact, platens, body force). Only before Δt is
  /// fixed (by the first step, time_step(), stable_time_step() or restore()): the stable step
  /// includes its stiffness. @throws std::logic_error afterwards
  void add_external_force(std::shared_ptr<ExternalForce> force);

  /// Prescribes the motion of a set of points (platen grips, supports): from then on every
  /// step sets their u(t) and v(t) from the motion instead of integrating them (their force
  /// still enters a and the outputs). @throws geom::InputError for a point index out of range
  void add_prescribed_motion(std::shared_ptr<const PrescribedMotion> motion);

  /// One velocity-Verlet step (DESIGN §3.5): v += Δt/2 a; u += Δt v; bonds break and forces
  /// are evaluated at the new u; v += Δt/2 a.
  void step();
  /// Evaluates bond breaking, forces and accelerations at the current state without
  /// advancing it (used once before the first step, and after set_displacement).
  void compute_forces();

  /// Relaxes the state to static equilibrium with the loading frozen at `time` (external
  /// forces and prescribed motions see t = time) by adaptive dynamic relaxation (Kilic &
  /// Madenci 2010): fictitious diagonal density λ_i = k_i/(2 safety²) from the stable-step
  /// stiffness, unit fictitious step, and at each iteration n the damping
  /// c = 2 sqrt(uᵀ¹K u / uᵀu), ¹K_ii = −(F_i^n − F_i^{n−1})/(λ_i v_i^{n−½}) (the local Rayleigh
  /// quotient), v^{n+½} = ((2 − c) v^{n−½} + 2 F^n/λ)/(2 + c), u^{n+1} = u^n + v^{n+½}, starting
  /// from rest (v^{½} = F⁰/(2λ)). No bond breaks (unless options.break_in_iterations); each iteration is one force evaluation and
  /// counts as a step; state().time becomes `time`. Friction springs advance with the
  /// fictitious slip (v times the unit step).
  /// @throws geom::InputError for bad options
  RelaxationResult relax(double time, const RelaxationOptions& options);
  /// Breaks the bonds stretched past s_c at the current state (DESIGN §3.2), with the loading
  /// at `time`, and re-evaluates the forces. @return bonds broken (pairs)
  std::size_t break_bonds(double time);

  /// Δt [s] of the next step; set by the first step (or time_step()) from the options and
  /// external forces. It stays fixed, unless a force bounds the step by its engaged springs
  /// (ExternalForce::bounds_step_when_engaged, ContactStepBound::measured): then every step
  /// lowers it as far as the springs engaged at the last evaluation need, and never raises it.
  double time_step();
  /// Δt of the first step [s] (time_step() while it has not changed).
  double initial_time_step();
  /// How often Δt has been lowered so far (this process; a restore keeps the checkpoint's Δt
  /// without counting).
  std::uint64_t time_step_changes() const { return step_control_.changes(); }
  /// The stable-step estimate before the safety factor [s] (with external stiffness).
  double stable_time_step();
  /// The same estimate from the bonds alone [s], without the external forces' stiffness.
  /// Set against stable_time_step(), it says whether contact or the platens set Δt.
  double bonds_only_time_step();
  /// The LPS diagonal's limit on Δt [s], and the points the PD estimate's step takes above
  /// safety × their own (TimeStepControl::lps_limit, stiff_points).
  double lps_step_limit();
  std::uint64_t stiff_points();

  double horizon() const { return horizon_; }
  const SolverOptions& options() const { return options_; }
  const SolverPoints& points() const { return points_; }
  const Bonds& bonds() const { return bonds_; }
  const SolverState& state() const { return state_; }
  /// Kind of each body of the model (#B).
  const std::vector<BodyKind>& body_kind() const { return body_kind_; }
  /// Critical stretch of each bond type (index 0 unused; +∞ unbreakable).
  const std::vector<double>& critical_stretch_by_type() const { return critical_stretch_; }
  /// #N×3 internal force density at the current state [N/m³] (after compute_forces/step).
  std::span<const double> internal_force_density() const { return f_internal_; }
  /// #N×3 external force density at the current state [N/m³].
  std::span<const double> external_force_density() const { return f_external_; }
  /// #N dilatation θ at the current state (affine-consistent points: tr ε̂).
  std::span<const double> dilatation() const { return theta_; }
  /// Whether point i (internal order) uses the affine fit of the surface correction now: its
  /// P was well conditioned at setup and its row has lost no bond. In a subdomain, for owned
  /// points only: a ghost's row is not here, and it takes its owner's force coefficients,
  /// which carry the owner's answer.
  bool uses_affine_fit(std::size_t i) const;

  /// #N inertia ρ' [kg/m³] the integration divides by: ρ, or more at mass-scaled points.
  std::span<const double> inertia() const { return step_control_.inertia(); }
  /// Mass added by the mass scaling so far, Σ (ρ' − ρ) V [kg] (0 without).
  double added_mass() const { return step_control_.added_mass(); }
  /// The model's mass Σ ρ V [kg], fixed order.
  double model_mass() const;
  /// Points whose inertia the mass scaling raised (ρ' > ρ).
  std::size_t mass_scaled_points() const;

  /// Kinetic energy Σ ½ ρ' V |v|² [J] (ρ' = ρ without mass scaling), summed in a fixed order.
  double kinetic_energy() const;
  /// Strain energy Σ V W (lps::energy_density) [J] at the current state, fixed order.
  double elastic_energy();
  /// #N strain energy density W at the current state [J/m³] (internal order).
  std::vector<double> strain_energy_density();
  /// The steps whose strain energy will be asked for: a step k with k % every == 0 sums the
  /// energy residual inside its force pass (the same bits as the separate residual pass), so
  /// elastic_energy() after it costs no bond pass. Any other state still gets its energy, by
  /// that separate pass. @param every steps between energy readings (0 = none; default)
  void set_energy_schedule(std::uint64_t every) { energy_every_ = every; }
  /// #N damage φ (internal order). Kept from the last call while no bond of this process's
  /// rows has broken since: a run asks at every new peak row (the peak frame), and before
  /// the first break that would be a pass over all bonds per row for zeros.
  const std::vector<double>& damage() const;
  /// Broken bonds, each pair once.
  std::size_t broken_bonds() const;

  /// Sets u (and marks the forces stale). @param u #N×3 displacement in input order [m]
  void set_displacement(std::span<const double> u);
  /// Sets v. @param v #N×3 velocity in input order [m/s]
  void set_velocity(std::span<const double> v);

  /// #N: internal index k → index of the point in the Model.
  const std::vector<std::uint32_t>& input_index() const { return points_.input_index; }
  /// A per-point array (internal order, `components` values per point) in input order.
  std::vector<double> to_input_order(std::span<const double> internal, int components) const;

  /// This rank's share of a distributed run; null for a single process.
  Subdomain* subdomain() const { return subdomain_.get(); }
  /// A subdomain that keeps ghost rows (Subdomain::keeps_ghost_rows): each ghost's bonds to
  /// the other local points in the layout of bonds() (offset, intact_count, neighbor; no
  /// per-bond data), with the broken flags of its owner's row; empty otherwise.
  const Bonds& ghost_rows() const { return ghost_rows_.rows(); }
  /// #N 1 where the point's whole row holds a broken bond (ghosts: their owners' rows); empty
  /// without ghost rows.
  std::span<const std::uint8_t> exposed() const { return ghost_rows_.exposed(); }

  /// Wall time of each phase so far (steps, force evaluations, energies).
  const PhaseTimes& phase_times() const { return times_; }

  SolverSnapshot snapshot() const;
  /// Continues from a snapshot of this simulation (same model, options, forces).
  /// @throws geom::InputError if the snapshot does not fit (sizes, bonds, Δt)
  void restore(const SolverSnapshot& s);

 private:
  struct Records;
  // Setup steps of the constructor (simulation_setup.cpp): bonds_ (a subdomain's owned rows)
  // and the ghost rows; the surface correction's constants and the stable step's K; the
  // records' positions.
  void build_bond_rows(const Model& model, const BondFilter& allow_bond);
  void setup_surface_correction();
  void setup_records();
  // Fixes Δt before the first step (TimeStepControl::fix).
  void finalize_time_step();
  // Bond breaking, f_internal_ and f_external_ at the current u (records packed if `pack`).
  void evaluate(double time, double dt, bool allow_breaking, bool pack);
  // The bond passes of evaluate: θ and f_internal_ at the records' u, breaking if allowed.
  void evaluate_bonds(bool allow_breaking);
  // ω_max² [1/s²] of M⁻¹K + diag(2κ/ρ) of the intact bonds at the reference state (#N κ
  // [N/m⁴] or empty; BondStepBound::measured), by Lanczos over force evaluations at small
  // displacements; u, the records and the forces' state are left as they were
  // (time_step_probe.cpp).
  double bond_frequency_squared(std::span<const double> kappa);
  void pack_displacements();
  // u and the half-step v of the prescribed points for the step from t0 to t1 (and records).
  void impose_motion(double t0, double t1, double dt);
  // a = (f_internal + f_external)/ρ at every point (ghosts: their owners' a).
  void update_acceleration();
  // Distributed run: gathers ρ and V on rank 0 once (collective).
  void gather_constants() const;

  SolverOptions options_;
  std::shared_ptr<Subdomain> subdomain_;
  double horizon_ = 0;
  SolverPoints points_;
  std::vector<BodyKind> body_kind_;
  Bonds bonds_;
  GhostRows ghost_rows_;  // ghost_rows(), exposed()
  std::vector<double> critical_stretch_;
  double min_critical_stretch_ = 0;
  std::uint64_t topology_hash_ = 0;
  std::vector<double> centre_;  // 3, subtracted from positions in the records
  std::unique_ptr<Records> records_;
  SolverState state_;
  std::vector<double> f_internal_, f_external_, theta_;
  std::vector<std::shared_ptr<ExternalForce>> forces_;
  std::vector<std::shared_ptr<const PrescribedMotion>> motions_;
  std::vector<double> stable_bulk_modulus_;  // #N K for the stable step (with correction)
  std::vector<std::uint8_t> affine_lps_mode_;  // #N 1: plain LPS in the affine model
  std::vector<double> affine_p_inv_;           // #N×21
  std::vector<double> strain_;                 // #N×6 reference strain of each point
  // Rank 0 of a distributed run: ρ and V of all points in global order (for the energies).
  mutable std::vector<double> gathered_density_, gathered_volume_;
  mutable bool constants_gathered_ = false;
  TimeStepControl step_control_;  // Δt, ρ' and the mass cap
  bool forces_current_ = false;
  // The force pass's energy residual (set_energy_schedule): wanted by the coming evaluate,
  // and valid for the state the forces are current for.
  std::uint64_t energy_every_ = 0;
  bool residual_wanted_ = false, residual_current_ = false;
  std::vector<double> residual_;  // #N
  // damage(): φ and the intact directed bonds it was computed for (a break lowers the count).
  mutable std::vector<double> damage_;
  mutable std::uint64_t damage_intact_ = ~std::uint64_t{0};
  PhaseTimes times_;
};

}  // namespace pd

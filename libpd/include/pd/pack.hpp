#pragma once
/// @file pack.hpp
/// `pack` (DESIGN.md §1, §6; the paper's §4.1): N particles placed without overlap in a tall
/// cylindrical mould, condensed under a body force of magnitude ρg with frictional, damped
/// contact until at rest, as a Model of stage packing. docs/pack.md gives the algorithm, the
/// defaults and why.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pd/body_force.hpp"
#include "pd/contact.hpp"
#include "pd/model.hpp"

namespace pd {

/// How the particles move while they condense.
enum class PackModel {
  rigid,  ///< rigid bodies driven by the net force and torque of their contact forces (fast)
  pd,     ///< deformable PD particles through the solver of pdsolve (the paper's way)
};
const char* to_string(PackModel m);
/// @throws geom::InputError for a name other than rigid or pd
PackModel pack_model_from_string(const std::string& s);

/// What the condensation reports while it runs.
struct PackProgress {
  std::uint64_t step = 0;
  double time = 0;            ///< simulated time [s]
  double max_time = 0;        ///< the limit [s]
  double kinetic_ratio = 0;   ///< E_k / E_ref (see PackOptions::kinetic_tolerance)
  double unbalanced = 0;      ///< mean unbalanced-force ratio
};

/// Options of `pack`. A field of 0 for a length, stiffness or step means "chosen from the
/// particles" as its comment says; docs/pack.md §4 gives the reasons for each default.
struct PackOptions {
  int count = 70;                ///< N particles, cycling through the bodies of the input
  double mould_diameter = 0.05;  ///< inner diameter D of the mould [m] (the paper: 50 mm)
  PackModel model = PackModel::rigid;
  /// The touch-aware contact between the particles (DESIGN §3.4), ContactOptions' defaults
  /// but for the stiffness. friction: μ between particles (the paper: 0.5; 0.45 and 0.4 too);
  /// damping_ratio: ζ (the paper: 5 %). Pack reads stiffness, friction, damping_ratio,
  /// contact_radius and skin, each 0 of the last three "chosen from the particles":
  /// - stiffness s [N/m] (c = 18 s/(π δ⁴)); 0: rigid model the s at which a contact ball of
  ///   median stiffness carrying the weight of a mean particle overlaps by `overlap_ratio` of
  ///   its radius, pd model 550e6 N/m (the paper's);
  /// - contact_radius r_c [m]; 0: rigid model 2.2 r' (it must exceed the touch distance 2r'),
  ///   pd model the contact's default (1.5 × the median point spacing, at least 2.5 r_max);
  /// - skin of the contact search [m]; 0: rigid model adaptive, 25 steps of the fastest
  ///   ball's motion between h/8 and h (h the ball spacing; the forces do not depend on it,
  ///   docs/pack.md §4), pd model the contact's own default (an eighth of the median point radius).
  ContactOptions contact{.stiffness = 0};
  double mould_friction = -1;    ///< μ between particles and mould; < 0: contact.friction
  BodyForceField::Kind body_force = BodyForceField::Kind::gravity;
  double gravity = 9.81;         ///< g = |f|/ρ [m/s²]
  std::uint64_t seed = 1;        ///< seeds the rotations, scales and positions
  double scale_min = 1.0;        ///< each particle is scaled about its centroid by a factor
  double scale_max = 1.0;        ///< drawn uniformly in [scale_min, scale_max]

  /// Rigid model, automatic stiffness: overlap of one ball under one particle's weight, as a
  /// fraction of the ball radius (docs/pack.md §4).
  double overlap_ratio = 0.02;
  /// Rigid model: radius r' of the contact balls over their spacing h (docs/pack.md §4).
  /// The balls' envelope dips between them by ~a²/(2r') at a distance a from a centre, the
  /// depth two surfaces can interpenetrate: r' = h keeps it below h/4; a larger r' needs a
  /// larger r_c (> 2r'), whose cost grows as r_c⁴.
  double ball_radius = 1.0;
  /// Rigid model: spacing h of the contact balls on each particle's surface mesh [m]; 0: the
  /// median spacing V^(1/3) of the surface points of the particles file.
  double ball_spacing = 0;
  /// Mass-proportional drag γ [1/s]: f = −γ m v on every particle (and −γ L on its spin).
  /// It bounds the falling speed (terminal speed g/γ ≈ 0.5 m/s at 20/s), so impacts do not
  /// push points through the surface layer the touch-aware contact sees, and removes the
  /// energy of the slow collective modes that contact damping barely touches. It vanishes at
  /// rest and so does not change which configurations are in equilibrium.
  double drag = 20;
  double time_step = 0;          ///< Δt [s]; 0: safety_factor × the stable estimate
  double safety_factor = 0.7;    ///< fraction of the stable step estimate, in (0, 1]

  /// Rest: E_k ≤ kinetic_tolerance × E_ref with E_ref = Σ M g d̄ (the work to lift every
  /// particle by one mean particle size d̄; 1e-6 ⇔ an rms speed of about 1.4 sqrt(1e-6 g d̄) ≈
  /// 0.5 mm/s) …
  double kinetic_tolerance = 1e-6;
  /// … and the mean over the particles of |F_net|/(M g) ≤ unbalanced_tolerance (drag left
  /// out of F_net, F_net averaged over the steps since the last check). A packing at rest
  /// keeps a noise floor of about 1 % (its contacts ring at their period of a few ms):
  /// measured on 70 NIST particles, the ratio wanders between 0.8 and 1.6 % for the last
  /// 40 % of the run at 0.01, while the particles no longer move.
  double unbalanced_tolerance = 0.02;
  double max_time = 5.0;         ///< simulated time after which the run stops at rest or not [s]
  int check_every = 50;          ///< steps between rest checks (and rows of the history)

  /// pd model: Young's modulus of the particles × this factor while packing. Elastic strains
  /// under a 20 cm column are ~1e-5 at 55 GPa and stay ≪ 1 % down to ~1e-3 of it, while the
  /// stable step grows with 1/sqrt(factor). 1: the particles' own E (the paper's).
  double pd_modulus_scale = 1.0;

  /// Spacing of the lattice that measures the rock fraction [m]; 0: d̄/40.
  double fraction_spacing = 0;
  /// Called at every check, from the calling thread.
  std::function<void(const PackProgress&)> progress;
};

/// What the run did.
struct PackReport {
  std::uint64_t steps = 0;
  double time = 0;               ///< simulated time [s]
  double time_step = 0;          ///< Δt [s]
  bool converged = false;        ///< both rest criteria met before max_time
  double kinetic_ratio = 0;      ///< E_k/E_ref at the end
  double unbalanced = 0;         ///< mean unbalanced-force ratio at the end
  double mean_size = 0;          ///< d̄, mean volume-equivalent diameter (6V/π)^(1/3) [m]
  double contact_stiffness = 0;  ///< s used [N/m]
  double initial_height = 0;     ///< height of the initial column above the floor [m]
  double height = 0;             ///< height of the packed bed: highest surface point − floor [m]
  double rock_fraction = 0;      ///< in the central region (NaN when the region is empty)
  double region_radius = 0;      ///< central region: r ≤ region_radius [m] …
  double region_bottom = 0;      ///< … and region_bottom ≤ z ≤ region_top [m]
  double region_top = 0;
  double coordination_number = 0;  ///< mean particle–particle contacts per particle
  /// Rock fraction by radius: annuli of d̄/2 from the axis out to the wall, over the central
  /// region's heights (the last annulus may be narrower), and by height: slabs of d̄/2 from the
  /// floor up to the highest surface point, over the mould's cross-section (bed_profile.hpp, lattice
  /// d̄/20). NaN where a bin is empty.
  std::vector<double> fraction_by_radius, fraction_by_height;
  /// Largest depth of a surface vertex of one particle inside another, over d̄ [-].
  double max_penetration = 0;
  /// Largest distance of a surface vertex outside the mould (beyond the wall or below the
  /// floor), over d̄ [-].
  double max_mould_penetration = 0;
  std::uint64_t contact_searches = 0;  ///< candidate searches of the touch-aware contact
  /// Points the contact works on: rigid model its balls, pd model the surface points.
  std::size_t contact_points = 0;
  double ball_radius = 0;        ///< rigid model: r' [m]
  /// Rigid model: the largest overlap of two contact balls over the run, (R − d)/R with
  /// R = r_i + r_j (a ball and the mould: overlap/r'). Near 1 a ball reaches through the
  /// surface layer the contact sees.
  double max_ball_overlap = 0;
  double wall_seconds = 0;       ///< of the condensation loop
};

/// Packs `count` particles of a particles file.
/// @param[in]  particles  a model of stage particles (each body one particle with its
///                        points and surface)
/// @param[in]  opt        options
/// @param[out] report     optional
/// @return the packing: transformed (rigid) or deformed (pd) points, surfaces moved with the
///         (best-fit) rigid motion of each particle, /packing filled
/// @throws geom::InputError for no particles, a body without surface or points, bad
///         options, or a mould narrower than a particle
Model pack(const Model& particles, const PackOptions& opt, PackReport* report = nullptr);

}  // namespace pd

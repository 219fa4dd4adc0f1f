#pragma once
/// @file contact.hpp
/// Touch-aware contact with damping and stick–slip friction between bodies of material points
/// (DESIGN.md §3.4, the paper's eqs. 11–16), and the short-range repulsion across broken bonds
/// inside a body. The core works on plain arrays (positions, velocities, radii, volumes, body
/// ids, surface flags, families as CSR), so that the PD solver (contact_force.hpp) and a
/// rigid-body model can share it. docs/contact.md gives the discrete equations and choices.
#include <cstdint>
#include <algorithm>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "pd/model.hpp"

namespace pd {

/// The direction of a direct contact's normal force (docs/contact.md §2).
enum class ContactDirection {
  /// Along the line from i to the touching point j*: a central pair force, conservative
  /// (its work depends only on the distance) and exact in linear and angular momentum. The
  /// default.
  centre_line,
  /// Along the current outward surface normal n_i of i, as the paper's eq. 12 writes it. The
  /// pair force then does not lie on the line between the points, and where n_i and −n_j* of
  /// the pair's two evaluations differ (curved or coarse surfaces) it pumps energy into the
  /// contact: measured on a rigid-packed lattice sample of 37 rocks, the kinetic energy grew
  /// ×3 per 10 steps until it blew up, at any time step (0.2 × the stable one too), with or
  /// without friction and damping.
  surface_normal,
};

/// What bounds the time step for the contact's stiffness (DESIGN §3.5).
enum class ContactStepBound {
  /// A static bound before the first step (TouchAwareContact::add_stiffness): every surface
  /// point pressed against a flat body of its own point density, as the direct point of its
  /// own contact and the j* of two more. Δt stays fixed; on a small horizon it is 2–4× below
  /// the bonds' own step and 2–3× below the step that is actually stable (docs/profile.md).
  estimate,
  /// The springs in touch now (TouchAwareContact::add_engaged_stiffness): the simulation
  /// lowers Δt whenever the contacts engaged at a step need it (never raises it), so Δt starts
  /// at the bonds' step and follows the contacts as they form (docs/profile.md).
  measured,
};

/// Parameters of the contact model. Defaults: the paper's Table 3, except r_c (see below).
struct ContactOptions {
  double stiffness = 550e6;      ///< s [N/m]: c = 18 s/(π δ⁴) (paper eq. 12)
  double friction = 0.5;         ///< Coulomb μ between bodies, ≥ 0
  /// μ of a pair that involves a platen body; < 0: `friction`
  double platen_friction = -1;
  double damping_ratio = 0.05;   ///< ζ of each contact's normal mode, in [0, 1)
  /// r_c [m], the radius of the contact neighbourhoods L_i (the paper: r_c = δ). 0:
  /// `contact_radius_factor` × the median point spacing V^(1/3) of the surface points, at
  /// least 2.5 r_max: the paper's r_c = δ makes the contact ~10× stiffer and the time step
  /// ~4–13× smaller (docs/contact.md). Must exceed the largest touch distance 2 r_max.
  double contact_radius = 0;
  double contact_radius_factor = 1.5;  ///< used when contact_radius = 0
  /// Verlet skin [m]: the candidate lists are rebuilt when some point has moved more than
  /// this since the last build. 0: an eighth of the median point radius.
  double skin = 0;
  /// Repulsion between points of one body whose bond has broken (fragments must not pass
  /// through each other; Peridigm issue #96).
  bool repulsion = true;
  /// Reduce the radii of surface points of different bodies that are closer than touching at
  /// the reference, so that the sample starts free of contact (touch_free_radii.hpp). Off,
  /// such pairs start with their full overlap.
  bool touch_free_reference = true;
  ContactDirection direction = ContactDirection::centre_line;
  /// Cap on the contact stiffness, as a multiple of the points' own PD bond stiffness
  /// (TouchAwareContact::cap_stiffness): with a small horizon (c = 18 s/(π δ⁴) grows as δ⁻⁴)
  /// or fine points the paper's s makes contacts far stiffer than the solids they join, and
  /// the stable step shrinks with them. Then the step stays ≥ 1/√(1 + cap) of the PD one.
  /// 0: no cap (the paper's s everywhere).
  double stiffness_cap = 0;
  ContactStepBound step_bound = ContactStepBound::estimate;
};

/// The points as the contact model sees them (structure of arrays, N points, one order).
struct ContactPoints {
  std::span<const double> x;             ///< #N×3 reference positions [m] (broken-bond |ξ|)
  std::span<const double> y;             ///< #N×3 current positions [m]
  std::span<const double> v;             ///< #N×3 velocities [m/s]
  std::span<const double> radius;        ///< #N point radius r [m], > 0
  std::span<const double> volume;        ///< #N point volume V [m³], > 0
  std::span<const double> density;       ///< #N ρ [kg/m³]
  std::span<const double> bulk_modulus;  ///< #N K [Pa] (stiffness of the repulsion)
  std::span<const int> body;             ///< #N body index 0..B−1
  std::span<const std::uint8_t> surface; ///< #N 1 on the surface of its body
  std::size_t size() const { return volume.size(); }
};

/// Families H_i and bonds as CSR in the layout of pd::Bonds: row i lists the neighbours of
/// point i, the intact ones first ([offset[i], offset[i] + intact_count[i]), ascending in the
/// neighbour index), then the broken ones. The intact entries of the same body are the family
/// H_i of the indirect contact points; an intact entry of another body is a bond that turns
/// contact off for that pair; broken entries of the same body are the repulsion pairs. A
/// rigid-body model passes the same-body neighbours within δ, all intact.
struct ContactFamilies {
  std::span<const std::uint64_t> offset;        ///< #N+1
  std::span<const std::uint32_t> intact_count;  ///< #N
  std::span<const std::uint32_t> neighbor;      ///< #entries
  /// A distributed run (ContactExchange): the ghosts' rows, whose rows above are empty (their
  /// owners hold them), as bonds to the other points of this process in the same layout;
  /// empty spans: none.
  std::span<const std::uint64_t> ghost_offset;        ///< #N+1
  std::span<const std::uint32_t> ghost_intact_count;  ///< #N
  std::span<const std::uint32_t> ghost_neighbor;      ///< #entries
  /// #N 1 where the point's whole row holds a broken bond (a ghost's row here is not whole);
  /// empty: read from the rows above.
  std::span<const std::uint8_t> exposed;
};

/// The derived lengths of the contact (ContactOptions' zeros resolved).
struct ContactScales {
  double contact_radius = 0;  ///< r_c [m]
  double skin = 0;            ///< Verlet skin [m]
  double max_radius = 0;      ///< r_max over all points [m]
  /// How far from a point the candidate search reaches [m]: the touch lists (2 r_max) and the
  /// neighbourhoods (r_c), padded by the skin on both sides.
  double reach() const { return std::max(contact_radius, 2 * max_radius) + 2 * skin; }
};

/// The contact's lengths for a set of points, as TouchAwareContact computes them: r_c from the
/// median spacing of the surface points (all points when none is on a surface) and r_max, the
/// skin from their median radius.
/// @param[in] opt      parameters (a non-zero contact_radius or skin is taken as given)
/// @param[in] volume   #N V [m³]
/// @param[in] radius   #N r [m]
/// @param[in] surface  #N 1 on the surface of its body
ContactScales contact_scales(const ContactOptions& opt, std::span<const double> volume,
                             std::span<const double> radius, std::span<const std::uint8_t> surface);

/// A direct contact whose touching point j* another process of a distributed run owns
/// (ContactExchange::trade).
struct SharedContact {
  std::uint32_t point = 0;    ///< i (local index: of the sender, on return of the receiver)
  std::uint32_t partner = 0;  ///< j* (likewise)
  int body = 0;               ///< j*'s body
  double force[3] = {0, 0, 0};  ///< on i (−it on j*) [N]
  double normal_force = 0;    ///< N [N]
  double stiffness = 0;       ///< k_n [N/m]
};

/// How the processes of a distributed run share the contact (pdsolve under MPI, docs/mpi.md;
/// ContactForce implements it over a Subdomain). Each process holds its owned points and the
/// ghosts around them, in the global order; it evaluates the contacts of its owned points only
/// and receives the contacts of other processes' points whose j* it owns, so the forces on its
/// owned points are the single process's, summed in the same order.
class ContactExchange {
 public:
  virtual ~ContactExchange() = default;
  /// #N 1 for the points this process owns.
  virtual std::span<const std::uint8_t> owned() const = 0;
  /// Whether `mine` is true on any process (collective): the processes search together.
  virtual bool any(bool mine) = 0;
  /// Called on every process before each candidate search (collective): the ghosts must hold
  /// every point within `reach` of an owned point.
  /// @throws geom::InputError when they may not
  virtual void before_search(double reach) = 0;
  /// Sends each contact to the owner of its j*; returns those the other processes sent here
  /// (collective).
  virtual std::vector<SharedContact> trade(std::span<const SharedContact> out) = 0;
  /// Copies the owners' values of a per-point array over the ghosts' (collective).
  virtual void update_ghosts(std::span<double> per_point) = 0;
};

/// The bodies: their kind (platen pairs may take another μ) and the body pairs that may share
/// bonds (only their point pairs need a "bonded?" query).
struct ContactBodies {
  std::span<const BodyKind> kind;       ///< #B
  std::span<const int> bondable_pairs;  ///< #P×2 body pairs that may hold bonds (rock–cement)
};

/// The points whose normals are wanted, with their neighbours: for point p, the members of its
/// family (same body, bonded) within 2 r_c + 2 skin of it, CSR. A PD body finds its current
/// normal from them (surface_normals.hpp); a rigid body rotates its reference normal.
struct NormalRequest {
  std::span<const std::uint32_t> points;            ///< #P point indices (ascending, distinct)
  std::span<const std::uint64_t> neighbor_offset;   ///< #P+1
  std::span<const std::uint32_t> neighbor;          ///< neighbours of point p at [offset[p], offset[p+1])
};

/// Fills the current outward unit normals of the requested points.
/// @param[in]  request  points and their neighbours
/// @param[out] normals  #P×3 unit normals; a zero row means "unknown" (the contact then uses
///                      the direction to the touching point)
using NormalFunction = std::function<void(const NormalRequest& request, std::span<double> normals)>;

/// A direct contact of the last evaluation: point i of body A touching body B.
struct DirectContact {
  std::uint32_t point = 0;    ///< i
  std::uint32_t partner = 0;  ///< j*, the nearest touching point of B
  int body = 0;               ///< B
  double normal_force = 0;    ///< N ≥ 0 of this contact's terms (elastic + damping) [N]
  /// k_n = ½ c S R/d² [N/m], the normal stiffness dN/d(overlap), also the stick spring's
  double stiffness = 0;
};

/// When TouchAwareContact::evaluate runs the candidate search.
enum class ContactSearch {
  /// When some point has moved more than the skin since the last search (every point's
  /// position is read to find out).
  automatic,
  /// Now: the caller knows (or fears) that some point has moved more than the skin.
  now,
  /// Not: the caller guarantees that no point has moved more than the skin since the last
  /// search (a rigid body's bound on its points' motion, say). Only the positions and
  /// velocities of watched_points() are read then. With the repulsion on (which reads other
  /// points too) it is `automatic`.
  skip,
};

/// What the last evaluation did (for readings, benchmarks and tests).
struct ContactStats {
  std::uint64_t evaluations = 0;     ///< calls of evaluate()
  std::uint64_t searches = 0;        ///< candidate searches (cell lists) run so far
  std::size_t direct_contacts = 0;   ///< (direct point, other body) contacts now
  std::size_t contact_points = 0;    ///< distinct direct contact points now
  std::uint64_t pair_terms = 0;      ///< (k, j) terms with |y_k − y_j| < r_c now
  std::uint64_t pair_checks = 0;     ///< (k, j) distances computed now
  std::uint64_t total_pair_terms = 0;  ///< Σ pair_terms over all evaluations
  std::size_t repulsion_pairs = 0;   ///< broken-bond pairs (directed) pushing apart now
  std::size_t touch_candidates = 0;  ///< entries of the touch lists (last search)
  std::size_t neighbourhood_candidates = 0;  ///< entries of the L candidate lists (last search)
  std::size_t slots_exhausted = 0;   ///< contacts without a free friction slot now
  double max_overlap_ratio = 0;      ///< max (r_i + r_j* − d)/(r_i + r_j*) over contacts now
};

/// The touch-aware contact of DESIGN §3.4. For each surface point i of body A and each other
/// body B: j* = the nearest surface point of B not bonded to i; if d = |y_i − y_j*| < r_i + r_j*,
/// i is a direct contact point with Δ_i = (r_i + r_j* − d)/d (eq. 11). Its terms are the pairs
/// (k, j), k ∈ {i} ∪ H_i (A), j ∈ L_i ∩ L_k (B, within r_c of i and of k), not bonded:
/// F_kj = ½ c Δ_i V_k V_j/|y_k − y_j| (eqs. 12–13). Their sum, with the contact's damping and
/// stick–slip friction (pd/contact_law.hpp), acts on the direct pair (i, j*): on i along −n_i
/// and on j* along +n_i, an equal and opposite pair (linear momentum exact; docs/contact.md §2
/// for why not term by term, and tests/pd/test_contact_indirect.cpp for that comparison).
/// Deterministic: the result does not depend on the number of threads.
class TouchAwareContact {
 public:
  /// @param[in] opt      parameters
  /// @param[in] horizon  δ [m] of c = 18 s/(π δ⁴)
  /// @param[in] bodies   body kinds and bondable pairs (copied)
  /// @param[in] points   the points (radius, volume, body, surface are read and checked)
  /// @throws geom::InputError for bad parameters, sizes, radii or volumes
  TouchAwareContact(const ContactOptions& opt, double horizon, const ContactBodies& bodies,
                    const ContactPoints& points);

  /// Contact forces at the current configuration.
  /// @param[in] p        points (y, v current)
  /// @param[in] f        families and bonds
  /// @param[in] normals  current outward normals of the direct contact points
  /// @param[in] dt       time since the last evaluation [s]; 0 re-evaluates the same
  ///                     configuration without touching the friction history
  /// @param[in] when     whether to search for candidates first (the first evaluation always
  ///                     does); the forces do not depend on it
  void evaluate(const ContactPoints& p, const ContactFamilies& f, const NormalFunction& normals, double dt,
                ContactSearch when = ContactSearch::automatic);

  /// Shares the contact with the other processes of a distributed run (ContactExchange):
  /// from now on only the owned points are direct contact points here. Call before
  /// cap_stiffness and the first evaluation.
  /// @throws geom::InputError when the exchange describes another number of points
  void distribute(std::shared_ptr<ContactExchange> exchange);

  /// The points whose positions and velocities the evaluations read until the next search
  /// (ascending): the points with touch candidates, their candidates and families. With
  /// ContactSearch::skip the other points may be stale.
  std::span<const std::uint32_t> watched_points() const { return watched_; }

  /// #N×3 contact force on each point [N] at the last evaluation (zero where none).
  std::span<const double> force() const { return force_; }
  /// Points whose force() may be non-zero (ascending).
  std::span<const std::uint32_t> loaded_points() const { return loaded_; }
  /// #B×3 total contact force on each body [N], summed in a fixed order (distributed: over
  /// this process's points, ghosts too; sum the owned points' force() instead).
  std::span<const double> body_force() const { return body_force_; }
  /// The direct contacts, ascending in (point, body) (distributed: those of the owned points
  /// and those received whose j* is owned).
  std::span<const DirectContact> contacts() const { return direct_; }

  /// Adds to kappa an estimate of the stiffness density [N/m⁴] the contact can give each point
  /// (for the stable time step, DESIGN §3.5), assuming every surface point near it is pressed
  /// against a flat body of the same point density (docs/contact.md). With
  /// ContactStepBound::measured it adds nothing: add_engaged_stiffness bounds the step then.
  /// @param[in]     p      points at the reference configuration (x, radius, body, surface)
  /// @param[in]     f      families
  /// @param[in]     reference_normal  #N×3 outward normals of the surface points, or empty
  /// @param[in,out] kappa  #N
  void add_stiffness(const ContactPoints& p, const ContactFamilies& f, std::span<const double> reference_normal,
                     std::span<double> kappa) const;

  /// Adds to kappa the stiffness densities [N/m⁴] of the contacts of the last evaluation,
  /// κ_k = Σ_c k_n,c / V_k over the contacts c in which k is the point i or its j*. The
  /// normal spring and the stick spring of a contact together act as k_n·I between i and j*,
  /// so the Gershgorin row of k is 2 Σ k_n, and Δt = sqrt(2ρ/(k_bonds + κ)) holds it exactly
  /// as it holds the bonds (stable_time_step.hpp).
  /// @param[in]     volume  #N V [m³]
  /// @param[in,out] kappa   #N; the points added to for the first time (κ was 0) are appended
  ///                        to `points`
  /// @param[in,out] points  the points with a non-zero κ (unordered, each once if kappa was
  ///                        zero on entry)
  void add_engaged_stiffness(std::span<const double> volume, std::span<double> kappa,
                             std::vector<std::uint32_t>& points) const;

  /// Applies ContactOptions::stiffness_cap: λ_i = min(1, cap · k_i / κ_i), κ_i the estimate
  /// of add_stiffness and k_i the point's bond stiffness density; a contact (i, j*) then uses
  /// c · min(λ_i, λ_j*), and add_stiffness reports λ_i κ_i. Call once, before the first
  /// evaluation; does nothing when the cap is 0.
  /// @param[in] p, f, reference_normal  as add_stiffness
  /// @param[in] bond_stiffness  #N k_i [N/m⁴] (bond_stiffness_density)
  void cap_stiffness(const ContactPoints& p, const ContactFamilies& f, std::span<const double> reference_normal,
                     std::span<const double> bond_stiffness);
  /// #N λ_i of cap_stiffness (empty: no cap).
  std::span<const double> stiffness_factor() const { return factor_; }

  /// The friction springs: per point kSlots slots of (t_x, t_y, t_z [N], partner body or −1),
  /// #N × kSlots × 4, fixed size. A slot belongs to the contact of the point with one body.
  std::span<double> history() {
    sprung_valid_ = false;  // the caller may set springs anywhere
    return springs_;
  }
  static constexpr int kSlots = 2;

  const ContactStats& stats() const { return stats_; }
  const ContactOptions& options() const { return opt_; }
  double contact_radius() const { return rc_; }
  double skin() const { return skin_; }
  /// Sets the Verlet skin from the next candidate search on (the lists of the last one keep
  /// theirs). The forces do not depend on the skin (every list is a superset of what the
  /// evaluations until the next search need, filtered exactly): a caller may trade the
  /// searches (a larger skin: fewer) against the candidates each evaluation walks (smaller).
  /// @param[in] skin  [m], > 0
  /// @throws geom::InputError for a skin ≤ 0 or not finite
  void set_skin(double skin);
  /// c = 18 s/(π δ⁴) [N/m⁵]
  double c() const { return c_; }

 private:
  // A direct contact (i, B) during an evaluation.
  struct Contact {
    std::uint32_t point = 0;    // direct contact point i (body A)
    std::uint32_t partner = 0;  // j*: nearest touching point of body B
    int body = 0;               // B
    std::uint32_t active = 0;   // index into active_ (the L candidates and family of i)
    double d = 0;               // |y_i − y_j*| [m]
    double R = 0;               // r_i + r_j* [m]
    double G[3] = {0, 0, 0};    // force on i, −it on j* [N]
    double normal_force = 0;    // N ≥ 0 [N]
    double kn = 0;              // dN/d(overlap) [N/m]
    double n[3] = {0, 0, 0};    // unit normal, outward of A at i
  };
  // The nearest point j* of one other body among i's touch candidates.
  struct Candidate {
    std::uint32_t partner;
    int body;
    double d2;  // |y_i − y_j*|² [m²]
  };
  struct PairScratch;  // one thread's buffers in pair_terms
  struct PairCounts {
    std::uint64_t terms = 0, checks = 0;  // ContactStats::pair_terms, pair_checks
    std::size_t exhausted = 0;            // ContactStats::slots_exhausted
  };

  void search(const ContactPoints& p, const ContactFamilies& f);
  // The steps of evaluate(), in order.
  bool search_due(const ContactPoints& p, const ContactFamilies& f, ContactSearch when);
  void refresh_bonds(const ContactFamilies& f);
  void find_touching(const ContactPoints& p, const ContactFamilies& f);  // found_, nfound_
  double make_contacts(const ContactPoints& p, const NormalFunction& normals);  // → max overlap ratio
  PairCounts pair_terms(const ContactPoints& p, const ContactFamilies& f, double dt);
  void release_springs(std::size_t N, double dt);
  // Distributed: sends the contacts of ghost partners to their owners, merges those received.
  void trade_contacts();
  void scatter();
  std::size_t repel(const ContactPoints& p, const ContactFamilies& f);  // → repulsion pairs
  void sum_bodies(const ContactPoints& p);
  void record(const PairCounts& counts, std::size_t repulsion, double max_overlap);
  // Parts of pair_terms: a contact's S = Σ_k Σ_j V_k V_j/|y_k − y_j| over its terms; the law
  // on the pair; i's friction spring for body B (null: none free).
  double contact_sum(const ContactPoints& p, const ContactFamilies& f, const Contact& c, PairScratch& s,
                     std::uint64_t& terms, std::uint64_t& checks);
  void apply_law(const ContactPoints& p, Contact& c, double S, double dt, bool* slot_used, std::size_t& exhausted);
  double* friction_slot(std::uint32_t i, int body, double dt, bool* slot_used);
  // Adds s·G to point k's force and marks it loaded.
  void load(std::uint32_t k, double s, const double* G);
  // add_stiffness without the cap
  void estimate_stiffness(const ContactPoints& p, const ContactFamilies& f, std::span<const double> reference_normal,
                          std::span<double> kappa) const;
  bool needs_search(const ContactPoints& p, const ContactFamilies& f) const;
  // Makes the candidate lists of active point a (cand_store_[a]).
  void candidates(std::size_t a, const ContactPoints& p, const ContactFamilies& f);
  bool bondable(int a, int b) const;
  double mu(int a, int b) const;

  ContactOptions opt_;
  std::shared_ptr<ContactExchange> exchange_;  // null: one process
  double horizon_ = 0, rc_ = 0, skin_ = 0, c_ = 0, r_max_ = 0;
  double next_skin_ = 0;  // set_skin's, applied at the next search; 0: none
  std::vector<BodyKind> kind_;
  std::vector<std::uint64_t> bondable_;  // sorted keys a·B + b, a < b
  std::size_t n_ = 0;

  // Candidate lists of the last search (DESIGN §3.4: rebuilt when a point moved > skin).
  std::vector<double> y_search_;                // #N×3 positions at the search
  std::vector<std::uint32_t> intact_search_;    // #active intact_count at the search
  std::vector<std::uint64_t> touch_offset_;     // #N+1
  std::vector<std::uint32_t> touch_;            // surface points of other bodies
  std::vector<std::uint8_t> touch_bonded_;      // bonded at the search
  std::vector<std::uint32_t> active_;           // points with touch candidates (ascending)
  std::vector<std::uint64_t> near_offset_;      // #active+1
  std::vector<std::uint32_t> near_;             // points of other bodies within r_c + 2 skin
  std::vector<std::uint64_t> fam_offset_;       // #active+1
  std::vector<std::uint32_t> fam_;              // same-body bonded points within 2 r_c + 2 skin
  std::vector<std::uint32_t> fam_count_;        // #active valid entries (bonds break)
  // Per near_ entry (i, j), made by candidates() at i's first evaluation after the search: the
  // k ∈ {i} ∪ family of i that were within r_c + 2 skin of j at the search, as positions t in
  // the family row (0: i itself, t: fam_[t − 1]), ascending; no other k can reach j before the
  // next search. Renumbered as the family shrinks. The top bit (detail::kBondedAtSearch) marks
  // a k bonded to j when the list was made: one not bonded then never is.
  std::vector<std::uint8_t> cand_built_;                // #active: lists made since the search
  std::vector<std::uint8_t> cand_dense_;                // #active: none kept, every k tested
  std::vector<std::uint8_t> dense_hint_;                // #N: dense at the point's last lists
  std::vector<std::vector<std::uint32_t>> cand_store_;  // #active: its entries' lists, in order
  std::vector<std::uint32_t> cand_begin_;               // #near: first in its point's store
  std::vector<std::uint32_t> cand_count_;               // #near valid entries (bonds break)
  std::vector<std::uint32_t> intact_at_search_;  // #N intact_row_count at the search
  std::vector<std::uint32_t> watched_;          // points the evaluations read (ascending)

  // Per evaluation.
  std::vector<Contact> contacts_;
  std::vector<std::uint32_t> cpoints_;  // the distinct direct contact points (ascending)
  std::vector<std::uint32_t> cfirst_;   // #cpoints+1: each one's first contact
  std::vector<Candidate> found_;       // scratch: per active point, kMaxBodies candidates
  std::vector<std::uint8_t> nfound_;
  std::vector<DirectContact> direct_;
  std::vector<double> force_, body_force_;
  std::vector<std::uint32_t> loaded_;
  std::vector<std::uint8_t> loaded_mark_;
  std::vector<double> springs_;
  std::vector<std::uint32_t> sprung_;  // points that may hold a spring (ascending) …
  bool sprung_valid_ = false;          // … when true; otherwise any point may
  std::vector<double> factor_;  // #N λ_i of the stiffness cap; empty: none
  ContactStats stats_;
};

}  // namespace pd

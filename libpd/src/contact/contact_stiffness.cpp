// The touch-aware contact's stiffness for the stable time step (docs/contact.md): the
// estimate against a mirrored flat contact, its cap, and the engaged contacts' own.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "contact_detail.hpp"

namespace pd {

using detail::capable;
using detail::dist2;
using geom::InputError;

void TouchAwareContact::add_stiffness(const ContactPoints& p, const ContactFamilies& f,
                                      std::span<const double> reference_normal, std::span<double> kappa) const {
  if (opt_.step_bound == ContactStepBound::measured) return;
  if (factor_.empty()) return estimate_stiffness(p, f, reference_normal, kappa);
  std::vector<double> k(p.size(), 0.0);
  estimate_stiffness(p, f, reference_normal, k);
  for (std::size_t i = 0; i < k.size(); ++i) kappa[i] += factor_[i] * k[i];
}

void TouchAwareContact::add_engaged_stiffness(std::span<const double> volume, std::span<double> kappa,
                                              std::vector<std::uint32_t>& points) const {
  auto add = [&](std::uint32_t k, double kn) {
    if (kappa[k] == 0) points.push_back(k);
    kappa[k] += kn / volume[k];
  };
  for (const Contact& c : contacts_) {
    if (!(c.kn > 0)) continue;
    add(c.point, c.kn);
    add(c.partner, c.kn);
  }
}

void TouchAwareContact::cap_stiffness(const ContactPoints& p, const ContactFamilies& f,
                                      std::span<const double> reference_normal,
                                      std::span<const double> bond_stiffness) {
  if (!(opt_.stiffness_cap > 0)) return;
  if (bond_stiffness.size() != p.size())
    throw InputError("contact: bond stiffness for " + std::to_string(bond_stiffness.size()) + " points, contact has " +
                     std::to_string(p.size()));
  std::vector<double> k(p.size(), 0.0);
  estimate_stiffness(p, f, reference_normal, k);
  factor_.assign(p.size(), 1.0);
  for (std::size_t i = 0; i < k.size(); ++i)
    if (k[i] > 0 && bond_stiffness[i] > 0) factor_[i] = std::min(1.0, opt_.stiffness_cap * bond_stiffness[i] / k[i]);
  // A ghost's estimate needs its whole row: its owner's factor.
  if (exchange_) exchange_->update_ghosts(factor_);
}

void TouchAwareContact::estimate_stiffness(const ContactPoints& p, const ContactFamilies& f,
                                           std::span<const double> reference_normal, std::span<double> kappa) const {
  const std::size_t N = p.size();
  const double rc2 = rc_ * rc_;
  // One body alone never touches another: its broken bonds' repulsion has the bond's own
  // stiffness, which the stable step holds already.
  bool several = false;
  for (std::size_t i = 1; i < N && !several; ++i) several = p.body[i] != p.body[0];
  if (!several) return;
  // The direct pair carries k_n = ½ c S_i R/d² (R/d² ≤ 1.1/R up to 5 % overlap). S_i is
  // estimated at the reference configuration with the other body taken as the mirror image
  // of i's own neighbourhood in the tangent plane r_i outside i (a flat contact of the same
  // point density). A point carries its own contact and is the touching point j* of the
  // other body's: kMultiplicity springs to points of its own mass, whose Gershgorin bound is
  // 2 k/m each (docs/contact.md; the tangential spring acts in the orthogonal directions).
  constexpr double kMultiplicity = 3;
  const std::span<const std::uint8_t> owned = exchange_ ? exchange_->owned() : std::span<const std::uint8_t>{};
#pragma omp parallel for schedule(dynamic, 64) if (N >= 1024)
  for (std::size_t i = 0; i < N; ++i) {
    // (a ghost's row is its owner's: its estimate is made there)
    if (!capable(p, f, i) || (!owned.empty() && !owned[i])) continue;
    const int A = p.body[i];
    double n[3] = {0, 0, 0};
    if (!reference_normal.empty()) {
      const double* n0 = &reference_normal[3 * i];
      const double len = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
      if (len > 0)
        for (int q = 0; q < 3; ++q) n[q] = n0[q] / len;
    }
    // Family of i within 2 r_c (farther points have no j within r_c of both).
    std::vector<std::uint32_t> fam{static_cast<std::uint32_t>(i)};
    for (std::uint64_t e = f.offset[i]; e < f.offset[i] + f.intact_count[i]; ++e) {
      const std::uint32_t k = f.neighbor[e];
      if (p.body[k] == A && dist2(&p.x[3 * k], &p.x[3 * i]) < 4 * rc2) fam.push_back(k);
    }
    const bool flat = n[0] != 0 || n[1] != 0 || n[2] != 0;
    if (!flat) n[2] = 1;  // no normal: mirror in an arbitrary plane (any is as good)
    // Mirror plane through x_i + r_i n, normal n: x' = x + 2 (s − (x − x_i)·n) n, s = r_i.
    // Only the points at or behind i's tangent plane take part: on a curved surface the
    // others stick out towards the plane, and their images would sit on top of them.
    std::vector<double> mj;  // mirrored points within r_c of i: x, y, z, V, r
    std::vector<std::uint32_t> behind;
    for (std::uint32_t k : fam) {
      double y[3];
      double s = 0;
      for (int q = 0; q < 3; ++q) s += (p.x[3 * k + q] - p.x[3 * i + q]) * n[q];
      if (s > 0) continue;
      behind.push_back(k);
      for (int q = 0; q < 3; ++q) y[q] = p.x[3 * k + q] + 2 * (p.radius[i] - s) * n[q];
      if (dist2(y, &p.x[3 * i]) < rc2) mj.insert(mj.end(), {y[0], y[1], y[2], p.volume[k], p.radius[k]});
    }
    double S = 0;
    for (std::uint32_t k : behind)
      for (std::size_t l = 0; l < mj.size(); l += 5) {
        // No pair is closer than touching (less the 5 % overlap the stiffness allows).
        const double touch = 0.95 * (p.radius[k] + mj[l + 4]);
        const double d2 = std::max(dist2(&p.x[3 * k], &mj[l]), touch * touch);
        if (d2 < rc2) S += p.volume[k] * mj[l + 3] / std::sqrt(d2);
      }
    const double kn = 0.5 * c_ * S * 1.1 / (2 * p.radius[i]);
    kappa[i] += 2 * kMultiplicity * kn / p.volume[i];
  }
}

}  // namespace pd

// The PD packing model (docs/pack.md §3): deformable particles through the solver of pdsolve
// (Simulation), with the touch-aware ContactForce between them, the body force, the mould
// and a drag, stepped until at rest.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <utility>

#include "pack_detail.hpp"
#include "parallel.hpp"
#include "pd/contact_force.hpp"
#include "pd/mould_force.hpp"
#include "pd/rigid_body.hpp"
#include "pd/simulation.hpp"

namespace pd::detail {

namespace {

/// f = −γ ρ v on every point (mass-proportional drag); keeps its last force density.
class Drag final : public ExternalForce {
 public:
  explicit Drag(double gamma) : gamma_(gamma) {}
  void add_forces(const Simulation& sim, const ForceEvaluation&, std::span<double> f) override {
    const SolverPoints& P = sim.points();
    const std::vector<double>& v = sim.state().v;
    last_.resize(v.size());
    const std::size_t n = P.size();
#pragma omp parallel for schedule(static) if (n >= kParallelMinPoints)
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        last_[3 * i + d] = -gamma_ * P.density[i] * v[3 * i + d];
        f[3 * i + d] += last_[3 * i + d];
      }
  }
  std::span<const double> last() const { return last_; }

 private:
  double gamma_;
  std::vector<double> last_;
};

}  // namespace

PackEnd run_pd(const PackStart& st, const PackOptions& opt) {
  Model model = *st.placed;
  for (Material& m : model.materials) m.youngs_modulus *= opt.pd_modulus_scale;
  SolverOptions so;
  so.damage = false;  // particles do not break while they are poured
  if (opt.time_step > 0) so.time_step = opt.time_step;
  so.safety_factor = std::min(0.9, std::max(opt.safety_factor, 0.1));
  Simulation sim(model, so);
  const SolverPoints& P = sim.points();
  const std::size_t N = P.size(), B = model.bodies.size();

  auto contact = std::make_shared<ContactForce>(sim, opt.contact);
  MouldContactOptions mopt;
  mopt.friction = opt.mould_friction >= 0 ? opt.mould_friction : opt.contact.friction;
  mopt.damping_ratio = opt.contact.damping_ratio;
  auto mould = std::make_shared<MouldForce>(sim, st.mould, mopt);
  auto drag = std::make_shared<Drag>(opt.drag);
  sim.add_external_force(contact);
  sim.add_external_force(mould);
  sim.add_external_force(std::make_shared<BodyForce>(st.field));
  sim.add_external_force(drag);
  const double dt = sim.time_step();

  std::vector<double> body_mass(B, 0.0);
  for (std::size_t i = 0; i < N; ++i) body_mass[P.body[i]] += P.density[i] * P.volume[i];
  const double g = st.field.magnitude;
  // Net force per body without the drag, Σ V (f_internal + f_external − f_drag) in point order,
  // summed over the steps since the last check: as in the rigid model, the mean filters out the
  // ringing of contacts and of the mould's stick springs on the soft surface points at rest (the
  // instantaneous sum kept the unbalanced ratio near 0.5 on a bed that no longer moved).
  std::vector<double> F_sum(3 * B, 0.0);
  std::size_t summed = 0;
  auto accumulate = [&]() {
    const auto fi = sim.internal_force_density();
    const auto fe = sim.external_force_density();
    const auto fd = drag->last();
    for (std::size_t i = 0; i < N; ++i)
      for (int d = 0; d < 3; ++d)
        F_sum[3 * P.body[i] + d] +=
            P.volume[i] * (fi[3 * i + d] + fe[3 * i + d] - (fd.empty() ? 0.0 : fd[3 * i + d]));
    ++summed;
  };
  auto check = [&]() {
    RestCheck r;
    r.kinetic_ratio = sim.kinetic_energy() / st.reference_energy;
    if (summed == 0) accumulate();  // the first check: the forces of the start
    double sum = 0;
    for (std::size_t b = 0; b < B; ++b) {
      const double* F = &F_sum[3 * b];
      sum += std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) / static_cast<double>(summed) / (body_mass[b] * g);
    }
    r.unbalanced = sum / static_cast<double>(B);
    std::fill(F_sum.begin(), F_sum.end(), 0.0);
    summed = 0;
    return r;
  };

  PackEnd end;
  end.contact_stiffness = opt.contact.stiffness;
  PackReport& rep = end.report;
  sim.compute_forces();
  run_to_rest(dt, opt, st.reference_energy, [&] {
    sim.step();
    accumulate();
  }, check, end);
  end.searches = contact->model().stats().searches;
  for (std::size_t i = 0; i < N; ++i) rep.contact_points += P.surface[i] ? 1 : 0;

  // Deformed positions in input order, and the best-fit rigid motion of each body (Kabsch,
  // volume-weighted) that carries its surface and normals.
  std::vector<double> y_int(3 * N);
  for (std::size_t k = 0; k < 3 * N; ++k) y_int[k] = P.x[k] + sim.state().u[k];
  end.y = sim.to_input_order(y_int, 3);
  const Points& X = model.points;
  std::vector<double> vol(B, 0.0), cx(3 * B, 0.0), cy(3 * B, 0.0);
  for (std::size_t i = 0; i < N; ++i) {
    const int b = X.body[i];
    vol[b] += X.volume[i];
    for (int d = 0; d < 3; ++d) cx[3 * b + d] += X.volume[i] * X.x[3 * i + d], cy[3 * b + d] += X.volume[i] * end.y[3 * i + d];
  }
  std::vector<Eigen::Matrix3d> H(B, Eigen::Matrix3d::Zero());
  for (std::size_t b = 0; b < B; ++b)
    for (int d = 0; d < 3; ++d) cx[3 * b + d] /= vol[b], cy[3 * b + d] /= vol[b];
  for (std::size_t i = 0; i < N; ++i) {
    const int b = X.body[i];
    const Eigen::Vector3d a(X.x[3 * i] - cx[3 * b], X.x[3 * i + 1] - cx[3 * b + 1], X.x[3 * i + 2] - cx[3 * b + 2]);
    const Eigen::Vector3d c(end.y[3 * i] - cy[3 * b], end.y[3 * i + 1] - cy[3 * b + 1], end.y[3 * i + 2] - cy[3 * b + 2]);
    H[b] += X.volume[i] * a * c.transpose();
  }
  end.rotation.resize(4 * B);
  end.centroid = cy;
  end.placed_centroid = cx;
  for (std::size_t b = 0; b < B; ++b) {
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H[b], Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
    const Eigen::Matrix3d Rm = svd.matrixV() * D * svd.matrixU().transpose();
    std::array<double, 9> R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R[3 * r + k] = Rm(r, k);
    const Quaternion q = quaternion_from_matrix(R);
    std::copy(q.begin(), q.end(), &end.rotation[4 * b]);
  }
  std::vector<double> fc(contact->force().begin(), contact->force().end());
  const auto fm = mould->contact().force();
  for (std::size_t k = 0; k < 3 * N; ++k) fc[k] += fm[k];
  end.contact_force = sim.to_input_order(fc, 3);
  std::set<std::pair<int, int>> pairs;
  for (const DirectContact& dc : contact->model().contacts()) {
    if (!(dc.normal_force > 0)) continue;
    const int a = P.body[dc.point], b = dc.body;
    pairs.insert({std::min(a, b), std::max(a, b)});
  }
  end.coordination_number = 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(B);
  return end;
}

}  // namespace pd::detail

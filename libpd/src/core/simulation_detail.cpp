#include "simulation_detail.hpp"

#include <cmath>
#include <limits>

#include "geom/error.hpp"

namespace pd::detail {

namespace {

// A material s_c of 0 means unbreakable.
double breakable(double s_c) { return s_c > 0 ? s_c : std::numeric_limits<double>::infinity(); }

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::vector<double> assign_bond_types(Bonds& bonds, std::span<const int> body, std::span<const int> material,
                                      std::span<const BodyKind> body_kind, std::span<const Material> materials,
                                      const SolverOptions& opt) {
  const std::size_t N = bonds.points();
  const std::size_t M = materials.size();
  std::vector<int> type_of(M * M * 3, -1);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> critical_stretch(1, inf);
  for (std::size_t i = 0; i < N; ++i) {
    for (std::uint64_t k = bonds.offset[i]; k < bonds.offset[i + 1]; ++k) {
      const std::size_t j = bonds.neighbor[k];
      const int bi = body[i], bj = body[j];
      const std::size_t mi = static_cast<std::size_t>(std::min(material[i], material[j]));
      const std::size_t mj = static_cast<std::size_t>(std::max(material[i], material[j]));
      const BodyKind ki = body_kind[bi], kj = body_kind[bj];
      const bool rock_cement = bi != bj && ((ki == BodyKind::rock && kj == BodyKind::cement) ||
                                            (ki == BodyKind::cement && kj == BodyKind::rock));
      const int cls = bi == bj ? 0 : (rock_cement ? 1 : 2);
      int& t = type_of[(mi * M + mj) * 3 + cls];
      if (t < 0) {
        double s_c = inf;
        if (opt.damage) {
          const double si = breakable(materials[mi].critical_stretch);
          const double sj = breakable(materials[mj].critical_stretch);
          s_c = (cls == 1 && opt.interface_critical_stretch >= 0) ? breakable(opt.interface_critical_stretch)
                                                                  : std::min(si, sj);
        }
        if (critical_stretch.size() > 255)
          throw geom::InputError("pdsolve input: more than 255 kinds of bonds (material pairs); "
                                 "merge materials");
        t = static_cast<int>(critical_stretch.size());
        critical_stretch.push_back(s_c);
      }
      bonds.type[k] = static_cast<std::uint8_t>(t);
    }
  }
  return critical_stretch;
}

std::uint64_t topology_hash(std::span<const std::uint32_t> input_index, const Bonds& bonds,
                            const SolverOptions& opt, std::span<const double> critical_stretch) {
  const std::size_t N = input_index.size();
  std::uint64_t h = 1469598103934665603ULL;
  const std::uint64_t n64 = N;
  h = fnv1a(h, &n64, sizeof n64);
  h = fnv1a(h, input_index.data(), N * sizeof(std::uint32_t));
  h = fnv1a(h, bonds.offset.data(), bonds.offset.size() * sizeof(std::uint64_t));
  h = fnv1a(h, bonds.neighbor.data(), bonds.neighbor.size() * sizeof(std::uint32_t));
  h = fnv1a(h, bonds.type.data(), bonds.type.size());
  h = fnv1a(h, bonds.xi_len.data(), bonds.xi_len.size() * sizeof(float));
  h = fnv1a(h, bonds.weight.data(), bonds.weight.size() * sizeof(float));
  // The options that change the model but not the bonds.
  const int model_options[4] = {static_cast<int>(opt.precision), static_cast<int>(opt.surface_correction),
                                opt.damage ? 1 : 0, opt.vectorize ? 1 : 0};
  h = fnv1a(h, model_options, sizeof model_options);
  h = fnv1a(h, critical_stretch.data(), critical_stretch.size() * sizeof(double));
  return h;
}

}  // namespace pd::detail

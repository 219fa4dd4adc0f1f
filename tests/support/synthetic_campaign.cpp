// synthetic_campaign: result files of a small made-up campaign for tests/cli/postproc.sh,
// written with the library's ResultWriter as pdsolve writes them, in the pipelines' layout
// DIR/samples/<scheme>/<fraction>/seed<k>/result.h5. Real samples through cement and pdsolve
// cost minutes each at any size that still fails like a CGM sample; postproc reads only the
// schema, so these stand in for them. Nothing here is physics: the curves are made up (σ = E ε
// to a UCS that grows with the fraction, then a linear drop), and so is the damage (a band that
// breaks, 2 mm thick at a height set by the seed).
//
//   synthetic_campaign DIR SEEDS SCHEME/FRACTION...
//   e.g. synthetic_campaign results 2 bonds/0.1 bonds/0.2 clogs/0.1 clogs/0.2
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "pd/model.hpp"
#include "pd/result_file.hpp"

namespace {

constexpr double kH = 1e-3;          // lattice spacing [m]
constexpr double kD = 0.01, kL = 0.02;  // the cylinder's diameter and height [m]

/// A lattice cylinder D 10 × H 20 mm on the z axis (bottom face at z = 0): rock where x < 0,
/// cement elsewhere, as /sample says of a sample of `scheme` at `fraction`, cement seed `seed`.
pd::Model cylinder(const std::string& scheme, double fraction, std::uint64_t seed) {
  pd::Model m;
  m.info.stage = pd::Stage::sample;
  m.materials = {pd::default_material("rock"), pd::default_material("cement")};
  m.bodies.kind = {int(pd::BodyKind::rock), int(pd::BodyKind::cement)};
  m.bodies.material = {0, 1};
  m.bodies.name = {"rock#0", "cement#1"};
  m.bodies.surface.resize(2);
  m.bodies.volume_correction = {1.0, 1.0};
  for (int k = 0; k < 20; ++k)
    for (int j = -5; j < 5; ++j)
      for (int i = -5; i < 5; ++i) {
        const double x = (i + 0.5) * kH, y = (j + 0.5) * kH, z = (k + 0.5) * kH;
        if (x * x + y * y > 0.25 * kD * kD) continue;
        m.points.x.insert(m.points.x.end(), {x, y, z});
        m.points.volume.push_back(kH * kH * kH);
        m.points.radius.push_back(0.5 * kH);
        m.points.body.push_back(x < 0 ? 0 : 1);
        m.points.surface.push_back(0);
      }
  m.points.normal.assign(m.points.x.size(), 0.0);
  pd::SampleInfo s;
  s.scheme = scheme;
  s.target_cement_fraction = fraction;
  s.cement_fraction = fraction;
  s.rock_fraction = 0.5;
  s.void_fraction = 0.5 - fraction;
  s.center = {0, 0, 0.5 * kL};
  s.diameter = kD;
  s.height = kL;
  s.platen_top = kL;
  s.seed = seed;
  m.sample = s;
  return m;
}

/// One result: E and UCS grow with the fraction (scheme 1 the stiffer and stronger), the seed
/// scatters E by ±2.5 % and the UCS by ±5 %; 151 history rows, the peak at row 100, a frame every 25 rows.
void write_result(const std::string& path, const std::string& scheme, double fraction, std::uint64_t seed) {
  const pd::Model m = cylinder(scheme, fraction, seed);
  const double factor = scheme == "bonds" ? 1.5 : 1.0;
  const double E = 5e9 * (1 + 10 * fraction) * factor * (1 + 0.05 * (double(seed) - 1.5));
  const double ucs = 2e6 * (1 + 10 * fraction) * factor * (1 + 0.1 * (double(seed) - 1.5));
  const double band = (0.3 + 0.2 * double(seed)) * kL;  // the broken band's mid-height [m]
  pd::ResultWriter w(path, m, "synthetic_campaign (tests/support: made-up curves and damage)");
  pd::History h;
  const std::size_t n = m.points.size();
  for (int k = 0; k <= 150; ++k) {
    const double eps = ucs / E * k / 100.0;
    const double sig = k <= 100 ? E * eps : ucs * (1.0 - 0.4 * (k - 100) / 50.0);
    h.append({{"step", double(10 * k)}, {"t", 1e-5 * k}, {"strain", eps}, {"stress", sig},
              {"strain_extensometer", 0.8 * eps}});
    if (k % 25 != 0) continue;
    pd::Frame f;
    f.step = 10 * k;
    f.t = 1e-5 * k;
    f.u.assign(3 * n, 0.0);
    f.v.assign(3 * n, 0.0);
    f.damage.assign(n, 0.0);
    // The band breaks from the peak on; before it a few per cent of bonds go all over.
    const double broken = k < 100 ? 0.02 * k / 100.0 : 0.5 + 0.5 * (k - 100) / 50.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double z = m.points.x[3 * i + 2];
      f.u[3 * i + 2] = -eps * z;
      f.damage[i] = std::abs(z - band) < kH ? broken : 0.05 * broken;
    }
    w.write_frame(f);
  }
  w.finish(h, {});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: synthetic_campaign DIR SEEDS SCHEME/FRACTION...\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const int seeds = std::stoi(argv[2]);
  try {
    for (int a = 3; a < argc; ++a) {
      const std::string point = argv[a];
      const std::size_t slash = point.find('/');
      if (slash == std::string::npos) throw std::invalid_argument(point + ": give SCHEME/FRACTION");
      const std::string scheme = point.substr(0, slash), fraction = point.substr(slash + 1);
      for (int s = 1; s <= seeds; ++s) {
        const auto folder = dir / "samples" / scheme / fraction / ("seed" + std::to_string(s));
        std::filesystem::create_directories(folder);
        write_result((folder / "result.h5").string(), scheme, std::stod(fraction), std::uint64_t(s));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synthetic_campaign: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

#include "pd/triaxial_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#include "geom/error.hpp"
#include "report_detail.hpp"

namespace pd {

namespace fs = std::filesystem;
using detail::csv_field;
using detail::format_g10;

MohrCoulombFit fit_mohr_coulomb(std::span<const double> sigma3, std::span<const double> sigma1) {
  if (sigma3.size() != sigma1.size())
    throw geom::InputError("Mohr-Coulomb fit: " + std::to_string(sigma3.size()) + " confining pressures but " +
                           std::to_string(sigma1.size()) + " peak stresses");
  const double n = static_cast<double>(sigma3.size());
  double s3 = 0, s1 = 0, s33 = 0, s31 = 0;
  for (std::size_t i = 0; i < sigma3.size(); ++i) {
    s3 += sigma3[i];
    s1 += sigma1[i];
    s33 += sigma3[i] * sigma3[i];
    s31 += sigma3[i] * sigma1[i];
  }
  const double det = n * s33 - s3 * s3;
  if (!(det > 1e-12 * n * s33))
    throw geom::InputError("Mohr-Coulomb fit: needs peaks at two or more different confining pressures");
  MohrCoulombFit f;
  f.n = sigma3.size();
  f.k = (n * s31 - s3 * s1) / det;
  f.sigma_c = (s1 - f.k * s3) / n;
  if (!(f.k > 1))
    throw geom::InputError("Mohr-Coulomb fit: slope k = " + format_g10(f.k) +
                           " is not above 1: the strength does not rise with the confining pressure");
  // k = (1 + sin φ)/(1 − sin φ) solved for sin φ; σ_c' = 2c cos φ/(1 − sin φ) for c.
  const double sin_phi = (f.k - 1) / (f.k + 1);
  f.friction_angle = std::asin(sin_phi);
  f.cohesion = f.sigma_c * (1 - sin_phi) / (2 * std::cos(f.friction_angle));
  double r2 = 0;
  for (std::size_t i = 0; i < sigma3.size(); ++i) {
    const double r = sigma1[i] - (f.sigma_c + f.k * sigma3[i]);
    r2 += r * r;
  }
  f.rms_residual = std::sqrt(r2 / n);
  return f;
}

namespace {

struct Group {
  std::vector<double> sigma3, sigma1;
  std::vector<std::size_t> members;
};

std::string peaks_csv(const std::vector<TriaxialPeak>& peaks) {
  std::ostringstream s;
  s << "name,group,confining_pressure_pa,peak_axial_stress_pa,peak_deviatoric_stress_pa,strain_at_peak\n";
  for (const TriaxialPeak& p : peaks)
    s << csv_field(p.name) << ',' << csv_field(p.group) << ',' << format_g10(p.confining_pressure) << ','
      << format_g10(p.peak_stress) << ',' << format_g10(p.peak_stress - p.confining_pressure) << ','
      << format_g10(p.strain_at_peak) << '\n';
  return s.str();
}

// The envelope's plot: per group its peaks (markers, σ₃ ascending) and its fitted line from σ₃ = 0.
void plot_envelope(const std::string& png, const std::map<std::string, Group>& groups,
                   const std::map<std::string, MohrCoulombFit>& fits, const PlotOptions& opt) {
  std::vector<CurveSeries> series;
  for (const auto& [name, g] : groups) {
    std::vector<std::size_t> order(g.sigma3.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g.sigma3[a] < g.sigma3[b]; });
    // Markers only: the peaks of several packings at one σ₃ joined by a line zig-zag.
    CurveSeries peaks{name + ": peaks", {}, {}, name, CurveStyle::points};
    for (std::size_t k : order) peaks.strain.push_back(g.sigma3[k]), peaks.stress.push_back(g.sigma1[k]);
    series.push_back(peaks);
    const auto fit = fits.find(name);
    if (fit == fits.end()) continue;
    const MohrCoulombFit& f = fit->second;
    const double top = peaks.strain.back();
    series.push_back({name + ": fit, φ " + format_g10(std::round(f.friction_angle * 1800 / std::numbers::pi) / 10) +
                          "°, c " + format_g10(std::round(f.cohesion * 1e-5) / 10) + " MPa",
                      {0.0, top}, {f.sigma_c, f.sigma_c + f.k * top}, name});
  }
  plot_curves(png, series, opt, "Mohr-Coulomb envelope",
              {"peak stresses", "Peak stresses against confining pressure", "sigma3[MPa] sigma1[MPa]",
               "Confining pressure σ₃ [MPa]", "Peak axial stress σ₁ [MPa]", 1e-6, 1e-6});
}

}  // namespace

void write_triaxial_report(const std::vector<TriaxialPeak>& peaks, const std::vector<CurveSeries>& curves,
                           const std::string& dir, bool plots, const PlotOptions& opt, std::vector<std::string>& files,
                           std::vector<std::string>& warnings) {
  if (peaks.empty()) return;
  const fs::path out(dir);
  detail::write_file_atomic((out / "triaxial.csv").string(), peaks_csv(peaks));
  std::map<std::string, Group> groups;
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    Group& g = groups[peaks[i].group];
    g.sigma3.push_back(peaks[i].confining_pressure);
    g.sigma1.push_back(peaks[i].peak_stress);
    g.members.push_back(i);
  }
  std::map<std::string, MohrCoulombFit> fits;
  std::ostringstream csv;
  csv << "group,n,sigma_c_prime_pa,k,friction_angle_deg,cohesion_pa,rms_residual_pa\n";
  for (const auto& [name, g] : groups) {
    try {
      const MohrCoulombFit f = fit_mohr_coulomb(g.sigma3, g.sigma1);
      fits[name] = f;
      csv << csv_field(name) << ',' << f.n << ',' << format_g10(f.sigma_c) << ',' << format_g10(f.k) << ','
          << format_g10(f.friction_angle * 180 / std::numbers::pi) << ',' << format_g10(f.cohesion) << ','
          << format_g10(f.rms_residual) << '\n';
    } catch (const geom::InputError& e) {
      warnings.push_back(name + ": no Mohr-Coulomb envelope: " + e.what());
    }
  }
  detail::write_file_atomic((out / "mohr_coulomb.csv").string(), csv.str());
  files.insert(files.end(), {"triaxial.csv", "mohr_coulomb.csv"});
  if (!plots) return;
  plot_curves((out / "q_strain.png").string(), curves, opt, "Triaxial tests",
              {"q–strain curves", "Deviatoric stress against axial strain", "strain[%] q[MPa]", "Axial strain ε [%]",
               "Deviatoric stress q = σ₁ − σ₃ [MPa]", 100.0, 1e-6});
  plot_envelope((out / "mohr_coulomb.png").string(), groups, fits, opt);
  files.insert(files.end(), {"q_strain.png", "mohr_coulomb.png"});
}

}  // namespace pd

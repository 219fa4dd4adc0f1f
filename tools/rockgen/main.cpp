// rockgen: random rock-like particle surfaces fitted to CT-scanned limestone (the embedded
// default particle source), or the closed mesh of a NIST spherical-harmonic file
// (DESIGN.md §6, docs/rockgen.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>

#include "cli.hpp"
#include "geom/cylinder_mesh.hpp"
#include "geom/error.hpp"
#include "geom/icosphere.hpp"
#include "geom/rockgen.hpp"
#include "geom/shape_measures.hpp"
#include "geom/spherical_harmonics_mesh.hpp"
#include "geom/spherical_harmonics_read.hpp"
#include "geom/wall_timer.hpp"
#include "geom/write_stl.hpp"

namespace fs = std::filesystem;

namespace {

// Text written to a file next to `path` and renamed onto it (DESIGN §6: no half files).
void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) {
      std::remove(tmp.c_str());
      throw geom::InputError(tmp + ": cannot write; check the folder and the free disk space");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw geom::InputError(path + ": cannot rename " + tmp + " to it (" + ec.message() + ")");
}

std::string rock_name(int i, int count) {
  const int width = std::max(4, static_cast<int>(std::to_string(count).size()));
  std::string s = std::to_string(i);
  return "rock-" + std::string(width - s.size(), '0') + s + ".stl";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rockgen: random rock-like particle surfaces (binary STL, metres) whose shape statistics are "
      "fitted to 24 CT-scanned limestone particles (docs/rockgen.md); or, with --from-sh, the "
      "closed mesh of a NIST spherical-harmonic coefficient file",
      "rockgen"};
  cli::Common common;
  geom::RockgenOptions opt;
  std::string output, size = "0.014:0.020", from_sh, unit = "mm";
  int max_degree = -1;
  app.add_option("-o,--output", output,
                 "output: a folder for rock-NNNN.stl + rocks.csv (created if absent); with "
                 "--from-sh the .stl file")
      ->required();
  auto* n_opt = app.add_option("-n,--count", opt.count, "number of rocks")->capture_default_str();
  auto* size_opt = app.add_option("--size", size,
                                  "range MIN:MAX of the equivalent-sphere diameter ESD = (6V/pi)^(1/3) "
                                  "[m], drawn uniformly per rock")
                       ->capture_default_str();
  auto* seed_opt = app.add_option("--seed", opt.seed, "random seed (same seed, same files)")->capture_default_str();
  app.add_option("--level", opt.level,
                 "icosphere subdivision level of each mesh, 0..8 (4: 2,562 vertices, 5,120 faces)")
      ->capture_default_str();
  auto* sh_opt = app.add_option("--from-sh", from_sh,
                                "mesh this spherical-harmonic file (NIST *-anm-*.dat format) instead of "
                                "generating rocks");
  app.add_option("--max-degree", max_degree,
                 "with --from-sh: highest SH degree used (-1 = all in the file)")
      ->capture_default_str()
      ->needs(sh_opt);
  app.add_option("--unit", unit,
                 "with --from-sh: length unit of the file read (mm or m; mm: NIST's files are in millimetres); "
                 "the STL and every length option are in metres")
      ->capture_default_str()
      ->check(CLI::IsMember({"mm", "m"}))
      ->needs(sh_opt);
  std::string cylinder, disc;
  double sphere = 0;
  auto* cyl_opt = app.add_option("--cylinder", cylinder,
                                 "write one circular cylinder D:H [m] (axis z, 256 sides, base at z = 0) "
                                 "to the -o .stl file instead, e.g. the paper's 0.05:0.1 specimen");
  auto* disc_opt = app.add_option("--disc", disc,
                                  "write one Brazilian disc D:t [m] (a cylinder of 256 sides on its edge: axis x from "
                                  "x = 0 to t, lowest point at z = 0) to the -o .stl file instead, e.g. 0.05:0.025");
  auto* sph_opt = cli::length(common, app.add_option("--sphere", sphere,
                                                     "write one sphere of this diameter [m] (icosphere of --level) "
                                                     "to the -o .stl file instead"),
                              sphere);
  sh_opt->excludes(n_opt)->excludes(size_opt)->excludes(seed_opt);
  for (auto* o : {cyl_opt, sph_opt, disc_opt})
    o->excludes(n_opt)->excludes(size_opt)->excludes(seed_opt)->excludes(sh_opt);
  cyl_opt->excludes(sph_opt)->excludes(disc_opt);
  disc_opt->excludes(sph_opt);
  cli::add_common(app, common, true);

  return cli::run(app, common, argc, argv, [&] {
    const geom::WallTimer timer;
    if (!cylinder.empty() || !disc.empty() || sphere != 0) {
      if (fs::is_directory(output))
        throw geom::InputError(output + " is a folder; with --cylinder, --disc or --sphere, -o names the .stl file");
      geom::Mesh mesh;
      if (!cylinder.empty()) {
        const auto dh = cli::parse_pair(cylinder, "--cylinder", "D:H in metres, e.g. --cylinder 0.05:0.1", false,
                                        true, "cylinder (D x H)");
        mesh = geom::cylinder_mesh({0.0, 0.0, 0.0}, 0.5 * dh[0], dh[1], 256);
      } else if (!disc.empty()) {
        const auto dt = cli::parse_pair(disc, "--disc", "D:t in metres, e.g. --disc 0.05:0.025", false, true,
                                        "disc (D x t)");
        if (dt[1] > dt[0])
          throw geom::InputError("--disc " + disc + ": t exceeds D; a Brazilian disc is at most as thick as wide");
        mesh = geom::cylinder_mesh({0.0, 0.0, 0.0}, 0.5 * dt[0], dt[1], 256);
        // On its edge: (x, y, z) -> (z, x, y + D/2), a rotation (orientation kept).
        for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
          double* p = &mesh.V[3 * v];
          const double x = p[0], y = p[1], z = p[2];
          p[0] = z, p[1] = x, p[2] = y + 0.5 * dt[0];
        }
      } else {
        mesh = geom::icosphere(opt.level);
        for (double& v : mesh.V) v *= 0.5 * sphere;
      }
      geom::write_stl(mesh, output,
                      !cylinder.empty() ? "pdcgm rockgen --cylinder" : !disc.empty() ? "pdcgm rockgen --disc"
                                                                        : "pdcgm rockgen --sphere");
      return;
    }
    if (!from_sh.empty()) {
      // NIST files are in mm (README of the data); the pipeline works in metres.
      const double scale = unit == "mm" ? 1e-3 : 1.0;
      const geom::ShCoefficients c = geom::read_sh_file(from_sh);
      if (max_degree < -1 || max_degree > c.n_max)
        throw geom::InputError("--max-degree " + std::to_string(max_degree) + ": " + from_sh +
                               " holds degrees 0.." + std::to_string(c.n_max) +
                               "; give a degree in that range, or -1 for all");
      const geom::Mesh mesh = geom::sh_mesh(c, opt.level, max_degree, scale);
      if (fs::is_directory(output))
        throw geom::InputError(output + " is a folder; with --from-sh, -o names the .stl file");
      const int used = max_degree < 0 ? c.n_max : max_degree;
      geom::write_stl(mesh, output,
                      "pdcgm rockgen --from-sh n" + std::to_string(used) + " L" + std::to_string(opt.level) + " m");
      if (!common.quiet) {
        const auto m = geom::shape_measures(mesh);
        std::fprintf(stderr,
                     "rockgen: %s -> %s: degrees 0..%d, %zu faces, ESD %.3f mm, L x W x T %.2f x %.2f x "
                     "%.2f mm\n",
                     from_sh.c_str(), output.c_str(), used, mesh.num_faces(), m.esd * 1e3,
                     m.length * 1e3, m.width * 1e3, m.thickness * 1e3);
      }
      return;
    }

    if (opt.count < 1)
      throw geom::InputError("-n " + std::to_string(opt.count) + ": the number of rocks must be at least 1");
    const auto range = cli::parse_pair(size, "--size", "the ESD range in metres as MIN:MAX, e.g. --size 0.014:0.020",
                                       true, true, "rocks");
    opt.esd_min = range[0];
    opt.esd_max = range[1];
    geom::RockgenStats stats;
    // Everything is generated and checked before the first file is touched, so bad input
    // leaves nothing behind.
    const auto rocks = geom::generate_rocks(opt, &stats);
    std::error_code ec;
    if (fs::exists(output) && !fs::is_directory(output))
      throw geom::InputError(output + " exists and is not a folder; -o names the output folder");
    fs::create_directories(output, ec);
    if (ec) throw geom::InputError(output + ": cannot create the folder (" + ec.message() + ")");

    std::string csv =
        "file,esd_m,length_m,width_m,thickness_m,volume_m3,l_over_t,w_over_t,b_over_a,c_over_b\n";
    int draws = 0;
    for (int i = 0; i < opt.count; ++i) {
      const std::string name = rock_name(i + 1, opt.count);
      geom::write_stl(rocks[i], (fs::path(output) / name).string(),
                      "pdcgm rockgen seed " + std::to_string(opt.seed) + " rock " + std::to_string(i + 1) + " m");
      const auto m = geom::shape_measures(rocks[i]);
      char row[512];
      std::snprintf(row, sizeof row, "%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f,%.6f,%.6f,%.6f\n", name.c_str(),
                    m.esd, m.length, m.width, m.thickness, m.volume, m.l_over_t, m.w_over_t,
                    m.b_over_a, m.c_over_b);
      csv += row;
      draws += stats.attempts[i];
    }
    // Rocks beyond this count, left by an earlier run into the same folder, would not match
    // rocks.csv: remove them.
    const std::regex pattern("rock-([0-9]+)\\.stl");
    for (const auto& e : fs::directory_iterator(output)) {
      std::smatch match;
      const std::string fname = e.path().filename().string();
      if (std::regex_match(fname, match, pattern) &&
          (std::stol(match[1]) > opt.count || fname != rock_name(static_cast<int>(std::stol(match[1])), opt.count)))
        fs::remove(e.path());
    }
    write_text_atomic((fs::path(output) / "rocks.csv").string(), csv);
    if (!common.quiet) {
      const double s = timer.seconds();
      std::fprintf(stderr,
                   "rockgen: %d rocks (ESD %.1f-%.1f mm, seed %llu, level %d) in %s/, %d shape draws, "
                   "%.2f s\n",
                   opt.count, opt.esd_min * 1e3, opt.esd_max * 1e3,
                   static_cast<unsigned long long>(opt.seed), opt.level, output.c_str(), draws, s);
    }
  });
}

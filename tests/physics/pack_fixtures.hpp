#pragma once
/// @file pack_fixtures.hpp
/// Particle sets and cached packings for the `pack` tests (header-only, so that
/// bench/bench_pack.cpp can use them too).
///
/// Particle sets: the 24 NIST MA111 particles (data/particles/nist-ma111) and 24 rockgen
/// rocks of 14–20 mm (seed 1), discretised by mesh2points' lattice method at 2 mm. The rigid
/// model takes its contact balls from the surface meshes (about 2 mm apart by default), so the
/// coarse interior points change only the mass properties (by well under 1 % of the inertia),
/// not the contact.
///
/// Packings are expensive (about a minute of CPU for 70 particles), so each (set, μ) is made
/// once per build tree into build/tests/pack_cache/ and read back by every test that needs it;
/// a lock file lets one process make it while the others wait (ctest runs tests in parallel).
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "geom/rockgen.hpp"
#include "geom/write_stl.hpp"
#include "pd/model.hpp"
#include "pd/pack.hpp"
#include "pd/particles_from_surfaces.hpp"
#include "pd/read_model.hpp"
#include "pd/write_model.hpp"
#include "test_support.hpp"

namespace pack_test {

/// Holds an exclusive lock on `path` while alive.
class FileLock {
 public:
  explicit FileLock(const std::filesystem::path& path) : fd_(::open(path.c_str(), O_CREAT | O_RDWR, 0644)) {
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~FileLock() {
    if (fd_ >= 0) ::flock(fd_, LOCK_UN), ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

inline std::filesystem::path cache_dir() {
  const auto dir = std::filesystem::path(PDCGM_BINARY_DIR) / "tests" / "pack_cache";
  std::filesystem::create_directories(dir);
  return dir;
}

/// Bumped when `pack` changes its answer, so that a build tree's older packings are not read
/// back (2: the mould's friction acts, docs/pack.md §7).
inline constexpr int kCacheVersion = 2;

/// Reads `name`.h5 from the cache, or makes it with `make` (under the lock) and writes it.
template <class Make>
pd::Model cached(const std::string& name_unversioned, Make make) {
  const std::string name = name_unversioned + "_v" + std::to_string(kCacheVersion);
  const auto file = cache_dir() / (name + ".h5");
  if (std::filesystem::exists(file)) return pd::read_model(file.string());
  FileLock lock(cache_dir() / (name + ".lock"));
  if (std::filesystem::exists(file)) return pd::read_model(file.string());
  pd::Model m = make();
  pd::write_model(file.string(), m);  // atomic: written to .tmp, then renamed
  return m;
}

/// Lattice particles (2 mm) of the 24 NIST particles; an empty model when the data is absent.
inline pd::Model nist_particles() {
  if (test::nist_dir().empty()) return {};
  return cached("nist_particles", [] {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(test::nist_dir() + "/stl")) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    pd::ParticleOptions po;
    po.method = "lattice";
    po.spacing = 0.002;
    po.unit = 1e-3;
    return pd::particles_from_surfaces(files, po);
  });
}

/// Lattice particles (2 mm) of 24 rockgen rocks, ESD 14–20 mm, seed 1 (rockgen's defaults).
inline pd::Model rockgen_particles() {
  return cached("rockgen_particles", [] {
    geom::RockgenOptions ro;
    ro.count = 24;
    const auto rocks = geom::generate_rocks(ro);
    const auto dir = cache_dir() / "rockgen";
    std::filesystem::create_directories(dir);
    std::vector<std::string> files;
    for (std::size_t i = 0; i < rocks.size(); ++i) {
      files.push_back((dir / ("rock-" + std::to_string(1000 + i).substr(1) + ".stl")).string());
      geom::write_stl(rocks[i], files.back(), "pack test rock");
    }
    pd::ParticleOptions po;
    po.method = "lattice";
    po.spacing = 0.002;
    return pd::particles_from_surfaces(files, po);
  });
}

/// The paper's packing (70 particles in a 50 mm mould under gravity, rigid model) of a
/// particle set at friction μ (particles and mould) and a seed, cached as `<set>_mu<μ>_s<seed>`.
inline pd::Model paper_packing(const std::string& set, double mu, std::uint64_t seed = 1) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_mu%.2f_s%llu", set.c_str(), mu, static_cast<unsigned long long>(seed));
  return cached(name, [&] {
    const pd::Model particles = set == "nist" ? nist_particles() : rockgen_particles();
    pd::PackOptions o;
    o.contact.friction = mu;
    o.seed = seed;
    return pd::pack(particles, o);
  });
}

}  // namespace pack_test

#pragma once
/// @file model.hpp
/// The data every pdcgm tool reads and writes: the in-memory image of the HDF5 schema of
/// DESIGN.md §2. Structure of arrays; all quantities SI (m, kg, s, Pa, N).
///
/// A `Model` is what one file holds up to the `sample` stage. Results (history, frames,
/// checkpoint state) are written by `ResultWriter` (result_writer.hpp) on top of a Model.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geom/mesh.hpp"

namespace pd {

/// Current schema version. Readers refuse files with a newer version.
inline constexpr int kSchemaVersion = 1;

/// Pipeline stage a file belongs to; each tool states which stages it accepts.
enum class Stage { particles, packing, sample, result };

const char* to_string(Stage s);
/// @throws geom::InputError for an unknown name
Stage stage_from_string(const std::string& s);

/// What a body is made of, as stored in /bodies/kind.
enum class BodyKind : int { rock = 0, cement = 1, platen = 2 };

/// A material: /materials/<name>. Defaults are the paper's granite (DESIGN.md §4).
struct Material {
  std::string name = "rock";
  double density = 2780.0;          ///< ρ [kg/m³]
  double youngs_modulus = 55e9;     ///< E [Pa]
  double poisson_ratio = 0.2;       ///< ν [-]
  double critical_stretch = 2.7e-4; ///< s_c [-]; 0 = unbreakable
  double horizon = 0.01;            ///< δ [m]

  double bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

/// Checks that a material is physical: ρ > 0, E > 0, −1 < ν < 0.5, s_c ≥ 0, δ > 0,
/// all finite. @throws geom::InputError naming `what`, the property and its value
void check_material(const Material& m, const std::string& what);

/// The paper's materials (DESIGN.md §4): "rock" (granite), "cement", "platen" (10× rock E).
/// @throws geom::InputError for another name
Material default_material(const std::string& name);

/// Material points: /points/*. N = x.size()/3.
struct Points {
  std::vector<double> x;          ///< #N×3 reference positions [m]
  std::vector<double> volume;     ///< #N point volumes [m³]
  std::vector<double> radius;     ///< #N point radii [m] (tet: insphere; lattice: h/2)
  std::vector<int> body;          ///< #N body index 0..B-1
  std::vector<std::uint8_t> surface;  ///< #N 1 on the body surface
  std::vector<double> normal;     ///< #N×3 outward unit normal, zero for interior points

  std::size_t size() const { return volume.size(); }
  /// Appends all points of `other`, shifting their body indices by `body_offset`.
  void append(const Points& other, int body_offset);
};

/// Bodies: /bodies/*. B = kind.size().
struct Bodies {
  std::vector<int> kind;            ///< #B BodyKind as int
  std::vector<int> material;        ///< #B index into Model::materials
  std::vector<std::string> name;    ///< #B e.g. "MA111-00003#12"
  std::vector<geom::Mesh> surface;  ///< #B closed triangle surface of each body [m]
  /// #B factor applied to the tet point volumes so that they sum to the enclosed volume
  /// of the input surface (DESIGN.md §1, mesh2points); 1 for lattice points.
  std::vector<double> volume_correction;

  std::size_t size() const { return kind.size(); }
};

/// /packing/* (stage ≥ packing): how `pack` arranged the particles.
struct PackingInfo {
  std::vector<double> rotation;     ///< #B×4 unit quaternion (w,x,y,z) applied to each body
  std::vector<double> translation;  ///< #B×3 translation [m] applied after the rotation
  std::string model = "rigid";      ///< rigid | pd
  std::string body_force = "gravity";  ///< gravity | isotropic
  double body_force_magnitude = 0;  ///< |f|/ρ [m/s²]
  double mould_diameter = 0;        ///< [m]
  double mould_floor_z = 0;         ///< [m]
  double friction = 0;              ///< μ used while packing
  double rock_fraction = 0;         ///< rock volume fraction in the central region
  double coordination_number = 0;   ///< mean contacts per particle
  std::uint64_t seed = 0;
  std::vector<double> contact_force;  ///< #N×3 contact force per point at rest [N]
  std::vector<double> history;      ///< #R×3 rows (step, kinetic energy [J], unbalanced ratio)
};

/// /sample/* (stage ≥ sample): the test specimen built by `cement`.
struct SampleInfo {
  std::string scheme = "none";      ///< none | bonds | clogs | clogs-defects
  double target_cement_fraction = 0;
  double cement_fraction = 0;       ///< achieved
  double rock_fraction = 0;
  double void_fraction = 0;
  std::array<double, 3> axis{0, 0, 1};     ///< loading axis (unit)
  std::array<double, 3> center{0, 0, 0};   ///< centre of the specimen [m]
  double diameter = 0;              ///< [m]
  double height = 0;                ///< H₀ [m]
  std::uint64_t seed = 0;
  std::vector<int> bondable_pairs;  ///< #P×2 body pairs whose points may be bonded (rock–cement)
  /// "rigid": planes at platen_bottom / platen_top; "body": PD bodies platen_bodies[0..1].
  std::string platen_mode = "rigid";
  double platen_bottom = 0;         ///< height of the bottom platen face along axis [m]
  double platen_top = 0;            ///< height of the top platen face along axis [m]
  double platen_diameter = 0;       ///< [m]
  std::array<int, 2> platen_bodies{-1, -1};  ///< (bottom, top) body indices in "body" mode
  /// s_c of the rock–cement bonds (DESIGN §3.3, set by `cement --interface-factor`); < 0: the
  /// smaller s_c of the two materials (files made before the option, and samples without cement).
  double interface_critical_stretch = -1;
  /// The test the sample is made for: "uniaxial" (a D × H cylinder along the axis, the
  /// default) or "brazilian" (a D × t disc whose axis is x, loaded along z across its
  /// vertical diameter: ASTM D3967, ISRM 1978; docs/cement.md). /sample@test is written only
  /// for a Brazilian disc (a file without it is uniaxial).
  std::string test = "uniaxial";
  /// Brazilian disc: its thickness t along x [m] (then diameter is D and height the loaded
  /// extent along z, D as well); 0 for a uniaxial sample.
  double thickness = 0;
};

/// The area pdsolve divides the mean platen force P by for /history/stress [m²]: π D²/4 for a
/// uniaxial cylinder (σ the axial stress); π D t / 2 for a Brazilian disc, so that the stress
/// is the disc's indirect tensile stress σ_t = 2P/(π D t) at its centre (Hertz 1883; ASTM
/// D3967 eq. 1) and its peak the tensile strength.
/// @param[in] s  the sample (test, diameter, thickness)
double loaded_area(const SampleInfo& s);

/// Root attributes of every file.
struct FileInfo {
  Stage stage = Stage::particles;
  int schema_version = kSchemaVersion;
  std::string creator;              ///< tool name, version and full command line
  std::string created;              ///< ISO 8601 time
};

/// Everything a particles / packing / sample file holds.
struct Model {
  FileInfo info;
  Points points;
  Bodies bodies;
  std::vector<Material> materials;
  std::optional<PackingInfo> packing;
  std::optional<SampleInfo> sample;

  /// Index of the material with this name, or -1.
  int find_material(const std::string& name) const;
  /// Index of `m` in materials, added if no material of that name exists.
  /// @throws geom::InputError if one of that name exists with other values
  int add_material(const Material& m);
  /// Checks sizes and indices (every array N or B long, indices in range).
  /// @throws geom::InputError naming the first inconsistency; `what` prefixes the message
  void check(const std::string& what) const;
};

/// The sample's point spacing h: the median V^(1/3) of the points of its rock and cement
/// bodies (platens never count), as the extensometer's bands and the damage pictures use it.
/// @return h [m]; NaN when the model has no such point
double sample_point_spacing(const Model& model);

}  // namespace pd

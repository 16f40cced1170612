#pragma once
// Inputs of the public API (docs/api.md): a mesh or volume file, a builtin, or arrays already in
// memory, made into the domain particles run on. The command line, Python and ParaView all
// load through here.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/io/load_volume.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/particles/domain.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// Which level sets of a volume the particles live on, and how its fields are derived
/// (API parameters iso, ptf, scale, max_memory, owned_box).
struct LevelSetOptions {
  std::vector<double> isovalues;  ///< narrow PTF peaks at these values (iso)
  std::string ptfFile;            ///< a particle transfer function file (ptf); not with isovalues
  std::optional<ParticleTransferFunction> ptf;  ///< a PTF built by the caller; wins over both
  /// Particles on every level set (weight 1 over the whole value range, iso "all"): a volume bake
  /// for play to choose among (Sec. V-B). Not with isovalues or a PTF file.
  bool allLevelSets = false;
  float scale = 1.0f;             ///< derivative kernel sigma, in smallest spacings (scale)
  size_t maxMemoryBytes = size_t(3) << 30;  ///< budget for the derived fields (max_memory)
  /// World box particles are born and move in (owned_box): one MPI rank's piece of a larger
  /// volume, whose samples outside the box are ghost layers that only shape the fields (their
  /// derivatives are then two-sided up to the box). nullopt = the whole volume.
  std::optional<Box3> ownedBox;
  /// The PTF when none of the above is given; empty = a narrow peak at the default isovalue
  /// (the builtin's, else Otsu's threshold of the data, logged).
  std::function<ParticleTransferFunction(const ScalarVolume&)> defaultPtf;
};

/// An input to load: a mesh file, a volume file or directory, or builtin:NAME?k=v.
struct InputOptions {
  std::string input;        ///< path or builtin spec (input)
  RawVolumeOptions raw;     ///< for a headerless raw volume
  LevelSetOptions levels;   ///< volumes only
};

/// A loaded input: the domain particles live on and, for volumes, the volume itself (the
/// renderer ray-casts it). Meshes are in the SurfaceDomain. Shared and immutable: any number of
/// simulations and renderers may use one input at once.
struct LoadedInput {
  std::shared_ptr<const Domain> domain;
  std::shared_ptr<const ScalarVolume> volume;  ///< null for meshes
  std::string name;            ///< the input spec or path ("" for arrays)
  bool builtin = false;        ///< a builtin:NAME
  /// Whether the level sets are the caller's (isovalues or a PTF given) or chosen from a file's
  /// data, not a builtin's own: the default rendering TF then shows them (renderingTf).
  bool levelSetsChosen = false;
  /// Volumes: the derivative kernel sigma the fields were made with, in smallest spacings.
  float fieldScale = 1.0f;
};

/// Whether `options` names a volume (a builtin volume, a volume extension, a directory, raw).
bool isVolume(const InputOptions& options);
/// Loads a file or builtin. ParameterError / InputError with one line for bad input; volume
/// options given for a mesh are an error (they would be silently ignored).
LoadedInput loadInput(const InputOptions& options);
/// A mesh already in memory (validated: finite vertices, indices in range, at least one face).
LoadedInput meshInput(TriMesh mesh, std::string name = "");
/// A volume already in memory (validated: finite samples, positive spacing) with its level sets.
LoadedInput volumeInput(ScalarVolume volume, const LevelSetOptions& levels, std::string name = "");
/// The same for a volume shared with the caller (not copied).
LoadedInput volumeInput(std::shared_ptr<const ScalarVolume> volume, const LevelSetOptions& levels,
                        std::string name = "");

/// An isovalue as messages print it (6 significant digits: "412", "0.5").
std::string formatIsovalue(double value);

}  // namespace kinvis

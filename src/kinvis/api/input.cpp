#include "kinvis/api/input.hpp"

#include <sstream>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "kinvis/volume/iso_choice.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {
namespace {

/// Volume-only options given for a mesh are a mistake worth one clear line, not silence.
void rejectVolumeOptions(const InputOptions& options) {
  const LevelSetOptions& l = options.levels;
  const char* given = !l.isovalues.empty() ? "iso" : !l.ptfFile.empty() ? "ptf" : l.ptf ? "ptf" : nullptr;
  if (given)
    throw ParameterError(given, "", std::string("applies to volumes only, and '") + options.input +
                                        "' is a mesh");
}

}  // namespace

std::string formatIsovalue(double value) {
  ClassicOStream s;
  s.precision(6);
  s << value;
  return s.str();
}

bool isVolume(const InputOptions& options) { return isVolumeInput(options.input, options.raw); }

LoadedInput meshInput(TriMesh mesh, std::string name) {
  validateMesh(mesh, name.empty() ? "mesh" : name);
  if (mesh.faceCount() == 0) throw InputError(name.empty() ? "mesh" : name, "", "has no triangles");
  LoadedInput in;
  in.domain = std::make_shared<SurfaceDomain>(std::move(mesh));
  in.name = std::move(name);
  return in;
}

namespace {

LoadedInput makeVolumeInput(std::shared_ptr<const ScalarVolume> shared, const LevelSetOptions& levels,
                            std::string name) {
  if (!levels.isovalues.empty() && !levels.ptfFile.empty())
    throw ParameterError("iso", "", "give isovalues or a PTF file, not both");
  if (levels.allLevelSets && (!levels.isovalues.empty() || !levels.ptfFile.empty()))
    throw ParameterError("iso", "", "'all' takes no isovalues and no PTF file beside it");
  FieldOptions fields;
  fields.scale = levels.scale;
  fields.maxMemoryBytes = levels.maxMemoryBytes;
  const bool given = !levels.isovalues.empty() || !levels.ptfFile.empty() || levels.ptf || levels.allLevelSets;
  const bool byDefault = !given && levels.defaultPtf;
  LoadedInput in;
  in.name = std::move(name);
  in.builtin = isBuiltinSpec(in.name);
  if (!given && !byDefault) {
    const IsoChoice choice = chooseIso(*shared);
    if (choice.fromData) log::info("iso " + formatIsovalue(choice.value) + " " + choice.reason + "; " +
                                    log::spelled("iso") + " to change");
  }
  in.levelSetsChosen = given || !in.builtin;
  in.fieldScale = levels.scale;
  ParticleTransferFunction ptf = levels.ptf            ? *levels.ptf
                                 : levels.allLevelSets ? ParticleTransferFunction::everywhere(*shared)
                                 : byDefault           ? levels.defaultPtf(*shared)
                                                 : makeParticleTf(*shared, levels.isovalues, levels.ptfFile);
  in.domain = std::make_shared<VolumeDomain>(shared, std::move(ptf), fields, levels.ownedBox);
  in.volume = std::move(shared);
  return in;
}

}  // namespace

LoadedInput volumeInput(ScalarVolume volume, const LevelSetOptions& levels, std::string name) {
  volume.validate();
  return makeVolumeInput(std::make_shared<const ScalarVolume>(std::move(volume)), levels, std::move(name));
}

LoadedInput volumeInput(std::shared_ptr<const ScalarVolume> volume, const LevelSetOptions& levels, std::string name) {
  volume->validate();
  return makeVolumeInput(std::move(volume), levels, std::move(name));
}

LoadedInput loadInput(const InputOptions& options) {
  if (!isVolume(options)) {
    rejectVolumeOptions(options);
    LoadedInput in;
    in.domain = std::make_shared<SurfaceDomain>(loadMesh(options.input));
    in.name = options.input;
    in.builtin = isBuiltinSpec(options.input);
    return in;
  }
  // From the header, before the samples are read: a scan this machine cannot hold is refused at
  // once. Whether the fields near its level sets fit --max-memory is known once the samples are.
  if (const auto dims = volumeDimsFromHeader(options.input, options.raw)) checkVolumeFitsMemory(options.input, *dims);
  return makeVolumeInput(std::make_shared<const ScalarVolume>(loadVolume(options.input, options.raw)),
                         options.levels, options.input);
}

}  // namespace kinvis

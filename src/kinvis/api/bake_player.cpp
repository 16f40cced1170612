#include "kinvis/api/bake_player.hpp"

#include "kinvis/api/render_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "kinvis/bake/binary_io.hpp"
#include "kinvis/bake/track_file.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

std::string fileIn(const BakeData& data, const std::string& name) {
  if (!data.manifest.files.count(name)) {
    throw InputError(data.dir + "/manifest.json", "files", "'" + name + "' is not listed (incomplete bake)");
  }
  return (std::filesystem::path(data.dir) / name).string();
}

template <class T>
T field(const BakeData& data, const nlohmann::json::json_pointer& where) {
  try {
    return data.manifest.info.at(where).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(data.dir + "/manifest.json", where.to_string(), "missing or of the wrong type");
  }
}

}  // namespace

BakeData loadBake(const std::string& dir, bool withTracks) {
  BakeData data;
  data.dir = dir;
  data.manifest = readBakeManifest(dir);
  using P = nlohmann::json::json_pointer;
  data.frames = field<int>(data, P("/loop/frames"));
  data.fps = field<double>(data, P("/loop/fps"));
  data.levels = field<int>(data, P("/levels"));
  const auto lo = field<std::vector<float>>(data, P("/bounds/0"));
  const auto hi = field<std::vector<float>>(data, P("/bounds/1"));
  if (lo.size() != 3 || hi.size() != 3 || data.frames < 1 || data.levels < 1 || !(data.fps > 0)) {
    throw InputError(dir + "/manifest.json", "", "bounds, loop frames, levels or fps out of range");
  }
  data.bounds.extend(Vec3f(lo[0], lo[1], lo[2]));
  data.bounds.extend(Vec3f(hi[0], hi[1], hi[2]));
  const std::string manifest = dir + "/manifest.json";
  if (data.manifest.info.contains("view")) {
    const auto view = parseViewConvention(field<std::string>(data, P("/view")));
    if (!view) throw InputError(manifest, "/view", "expected y-up, z-up or anatomical");
    data.view = *view;
  }
  if (data.manifest.info.contains("camera")) data.camera = field<std::string>(data, P("/camera"));
  if (data.manifest.info.contains("particle_size_px")) {
    data.particleSize = field<float>(data, P("/particle_size_px"));
    if (!(data.particleSize >= 0.5f && data.particleSize <= 64))
      throw InputError(manifest, "/particle_size_px", "expected 0.5 to 64 pixels");
  }
  if (data.isVolume()) {
    data.volume = std::make_shared<ScalarVolume>(decodeScalarVolume(readFileBytes(fileIn(data, "volume.bin")), fileIn(data, "volume.bin")));
    FieldOptions fieldOptions;  // the scale the particles followed (bakes before it was recorded: 1)
    if (data.manifest.info.contains("volume") && data.manifest.info["volume"].contains("field_scale"))
      fieldOptions.scale = field<float>(data, P("/volume/field_scale"));
    if (!(fieldOptions.scale >= 0.25f && fieldOptions.scale <= 16))
      throw InputError(manifest, "/volume/field_scale", "expected 0.25 to 16 voxels");
    data.fields = std::make_shared<const VolumeFields>(*data.volume, fieldOptions);
    if (data.manifest.info["volume"].contains("rendering_tf"))
      data.renderingTf = TransferFunction::parse(field<std::string>(data, P("/volume/rendering_tf")), manifest);
    const std::string path = fileIn(data, "particles-volume.bin");
    std::ifstream file(path, std::ios::binary);
    data.particles = readEncodedSequence(file, path);
    const auto dims = field<std::vector<int>>(data, P("/volume/grid"));
    const auto origin = field<std::vector<float>>(data, P("/volume/grid_origin"));
    if (dims.size() != 3 || origin.size() != 3) throw InputError(manifest, "/volume/grid", "expected three numbers");
    data.grid.dims = Vec3i(dims[0], dims[1], dims[2]);
    data.grid.origin = Vec3f(origin[0], origin[1], origin[2]);
    data.grid.voxelSize = field<float>(data, P("/volume/voxel_size"));
    data.splatRadiusVoxels = field<float>(data, P("/volume/particle_radius_voxels"));
    if (!(data.splatRadiusVoxels >= 0.3f && data.splatRadiusVoxels <= 8))
      throw InputError(manifest, "/volume/particle_radius_voxels", "expected 0.3 to 8 voxels");
    if (data.particles->dims() != data.grid.dims || data.particles->frameCount() != data.frames) {
      throw InputError(path, "", "particle volume does not match manifest.json (grid or frame count)");
    }
  } else {
    data.mesh = decodeAtlasMesh(readFileBytes(fileIn(data, "atlas-mesh.bin")), fileIn(data, "atlas-mesh.bin"));
    data.layers = readTextureLayers(fileIn(data, "surface-frames.bin"));
    if (data.layers.frames != data.frames || data.layers.levels != data.levels) {
      throw InputError(fileIn(data, "surface-frames.bin"), "", "frames or levels do not match manifest.json");
    }
    if (data.manifest.files.count("surface-texture.bin")) {
      const std::string path = fileIn(data, "surface-texture.bin");
      data.texture = decodeSurfaceTexture(readFileBytes(path), path);
      if (data.texture.size != data.layers.size) throw InputError(path, "", "atlas size does not match surface-frames.bin");
      data.textureStrength = field<float>(data, P("/surface_texture/strength"));
    }
  }
  if (withTracks) {
    data.tracks = decodeTracks(readFileBytes(fileIn(data, "tracks.bin")), fileIn(data, "tracks.bin"));
    if (data.tracks.frames != data.frames) throw InputError(fileIn(data, "tracks.bin"), "", "frame count does not match manifest.json");
  }
  return data;
}

TransferFunction defaultPlayTf(const BakeData& data) {
  return data.renderingTf ? *data.renderingTf : presetTfFor(data.manifest.info.value("input", ""));
}

LevelBlend levelBlendFor(float density, int levels) {
  LevelBlend blend;
  const float lowest = levelDensity(levels - 1);
  density = std::clamp(density, lowest, 1.0f);
  // Coverage of sparse particles grows about linearly with their number, so blend linearly.
  int a = 0;
  while (a + 1 < levels && levelDensity(a + 1) >= density) ++a;
  blend.a = a;
  blend.b = std::min(a + 1, levels - 1);
  if (blend.b != blend.a) {
    blend.weight = (levelDensity(a) - density) / (levelDensity(a) - levelDensity(blend.b));
  }
  return blend;
}

BakePlayer::BakePlayer(std::shared_ptr<const BakeData> shared, const TransferFunction& tf)
    : owner_(std::move(shared)), data_(*owner_) {
  const BakeData& data = data_;
  SceneContent content;
  if (data.isVolume()) {
    content.volume = data.volume.get();
    content.fields = data.fields.get();
    content.tf = tf;
  } else {
    content.atlasMesh = &data.mesh;
  }
  scene_ = std::make_unique<SceneRenderer>(content);
  if (data.isVolume()) {
    decoder_ = std::make_unique<TemporalVolumeDecoder>(*data.particles);
    allValues_ = ParticleTransferFunction::everywhere(*data.volume);  // scans the volume: once
    gpuBytes_ = decoder_->gpuBytes();
    scene_->volumePass()->setParticleVolume(decoder_->texture(), data.grid, data.splatRadiusVoxels);
  } else {
    const TextureLayers& t = data.layers;
    const int layers = t.frames * t.levels;
    int mips = 1;
    while ((t.size >> mips) >= 64 && mips < 4) ++mips;  // gutters hold a few texels: stop early
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &layers_);
    glTextureStorage3D(layers_, mips, GL_R8, t.size, t.size, layers);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int l = 0; l < layers; ++l) {
      glTextureSubImage3D(layers_, 0, 0, 0, l, t.size, t.size, 1, GL_RED, GL_UNSIGNED_BYTE, t.data(l));
    }
    glGenerateTextureMipmap(layers_);
    glTextureParameteri(layers_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(layers_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(layers_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(layers_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gpuBytes_ = t.texels.size() * 4 / 3;
    if (data.texture.size > 0) {
      texture_ = std::make_unique<SurfaceTextureGl>(data.texture.texels, data.texture.size);
      gpuBytes_ += data.texture.texels.size() * 4 / 3;
    }
  }
}

BakePlayer::~BakePlayer() {
  if (layers_) glDeleteTextures(1, &layers_);
}

void BakePlayer::buildInstances(const CameraView& view, int frame, const PlaySettings& play) {
  const LoopedSequence& loop = data_.tracks;
  const LoopSample* s = loop.frame(frame);
  const size_t n = loop.frameSize(frame);
  // Room for all, trimmed to the kept ones below (one resize, not one per particle).
  for (auto* a : {&px_, &py_, &pz_, &dx_, &dy_, &dz_, &nx_, &ny_, &nz_}) a->resize(n);
  id_.resize(n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    if (levelRank(s[i].id) >= play.density) continue;  // the same nesting as the texture levels
    if (data_.isVolume() && play.ptf && !(play.ptf->at(s[i].iso) > 0)) continue;
    px_[k] = s[i].x, py_[k] = s[i].y, pz_[k] = s[i].z;
    dx_[k] = s[i].dx, dy_[k] = s[i].dy, dz_[k] = s[i].dz;
    nx_[k] = s[i].nx, ny_[k] = s[i].ny, nz_[k] = s[i].nz;
    id_[k] = s[i].id;
    ++k;
  }
  for (auto* a : {&px_, &py_, &pz_, &dx_, &dy_, &dz_, &nx_, &ny_, &nz_}) a->resize(k);
  id_.resize(k);
  ParticleStyle style = play.style;
  style.color = play.particleColor;
  appearance_.setStyle(style);
  ViewInfo info{view.eye, view.lightDirWorld, view.worldPerPixel};
  info.hiddenSide = scene_->hiddenSideSign(view);
  AppearanceInput tracks;
  tracks.px = px_, tracks.py = py_, tracks.pz = pz_;
  tracks.dx = dx_, tracks.dy = dy_, tracks.dz = dz_;
  tracks.id = id_;
  tracks.nx = nx_, tracks.ny = ny_, tracks.nz = nz_;
  appearance_.update(tracks, info, instances_);
}

void BakePlayer::draw(const CameraView& view, SceneSettings settings, int frame, const PlaySettings& play) {
  frame = ((frame % data_.frames) + data_.frames) % data_.frames;
  instances_.clear();
  SurfaceParticleTexture texture;
  const SurfaceOrientedTexture oriented{texture_ ? texture_->id() : 0, data_.textureStrength};
  if (texture_) settings.surfaceTexture = &oriented;
  if (play.tracks) {
    buildInstances(view, frame, play);
    settings.shape = play.style.shape;
  } else if (!data_.isVolume()) {
    const LevelBlend blend = levelBlendFor(play.density, data_.levels);
    texture.array = layers_;
    texture.layerA = data_.layers.layer(blend.a, frame);
    texture.layerB = data_.layers.layer(blend.b, frame);
    texture.blend = blend.weight;
    texture.color = play.particleColor;
    settings.surfaceParticles = &texture;
  }
  if (data_.isVolume()) {
    VolumePass& volume = *scene_->volumePass();
    const ParticleTransferFunction& ptf = play.ptf ? *play.ptf : *allValues_;
    if (!ptfInUse_ || ptfInUse_->scalars() != ptf.scalars() || ptfInUse_->weights() != ptf.weights()) {
      volume.setParticleTransferFunction(ptf);  // a table upload, only when the PTF changed
      ptfInUse_ = ptf;
    }
    if (play.tracks) {
      volume.setParticleVolume(0, data_.grid, data_.splatRadiusVoxels);
    } else {
      if (decoder_->frame() != frame) decoder_->decode(frame);
      volume.setParticleVolume(decoder_->texture(), data_.grid, data_.splatRadiusVoxels);
      settings.volume.particleColor = play.particleColor;
    }
  }
  scene_->draw(view, settings, instances_, data_.bounds.diagonal());
}

}  // namespace kinvis

#include "kinvis/bake/bake_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "kinvis/bake/binary_io.hpp"

namespace kinvis {

namespace {
constexpr char kMeshMagic[9] = "kvatlasm";
constexpr char kLayersMagic[9] = "kvsurftx";
constexpr char kVolumeMagic[9] = "kvvolume";
constexpr char kTextureMagic[9] = "kvorient";
constexpr uint32_t kBakeFileVersion = 1;
}  // namespace

std::string encodeAtlasMesh(const AtlasMesh& mesh) {
  BinaryWriter out(kMeshMagic, kBakeFileVersion);
  out.putArray(mesh.positions);
  out.putArray(mesh.normals);
  out.putArray(mesh.uv);
  out.putArray(mesh.triangles);
  return out.bytes();
}

AtlasMesh decodeAtlasMesh(std::string bytes, const std::string& source) {
  BinaryReader in(std::move(bytes), source, kMeshMagic, kBakeFileVersion);
  AtlasMesh mesh;
  mesh.positions = in.getArray<Vec3f>();
  const size_t n = mesh.positions.size();
  mesh.normals = in.getArray<Vec3f>(n);
  mesh.uv = in.getArray<Vec2f>(n);
  const size_t at = in.position();
  mesh.triangles = in.getArray<std::array<int32_t, 3>>();
  in.expectEnd();
  for (size_t i = 0; i < n; ++i) {
    if (!mesh.positions[i].allFinite() || !mesh.normals[i].allFinite() ||
        !(mesh.uv[i].minCoeff() >= 0 && mesh.uv[i].maxCoeff() <= 1)) {
      in.fail(12, "vertex " + std::to_string(i) + ": non-finite position/normal or uv outside [0,1]");
    }
  }
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int32_t v : mesh.triangles[f]) {
      if (v < 0 || size_t(v) >= n) in.fail(at, "triangle " + std::to_string(f) + " has vertex " + std::to_string(v) + " of " + std::to_string(n));
    }
  }
  return mesh;
}

std::string encodeSurfaceTexture(const SurfaceTextureImage& image) {
  BinaryWriter out(kTextureMagic, kBakeFileVersion);
  out.put(int32_t(image.size));
  out.putArray(image.texels);
  return out.bytes();
}

SurfaceTextureImage decodeSurfaceTexture(std::string bytes, const std::string& source) {
  BinaryReader in(std::move(bytes), source, kTextureMagic, kBakeFileVersion);
  SurfaceTextureImage image;
  image.size = in.get<int32_t>();
  if (image.size < 1 || image.size > 16384) in.fail(12, "atlas size " + std::to_string(image.size) + " out of range");
  image.texels = in.getArray<uint8_t>(size_t(image.size) * size_t(image.size));
  in.expectEnd();
  return image;
}

void writeTextureLayers(const TextureLayers& layers, const std::string& path) {
  BinaryWriter header(kLayersMagic, kBakeFileVersion);
  header.put(int32_t(layers.size));
  header.put(int32_t(layers.frames));
  header.put(int32_t(layers.levels));
  header.put(uint64_t(layers.texels.size()));
  std::ofstream file(path, std::ios::binary);
  file.write(header.bytes().data(), std::streamsize(header.bytes().size()));
  file.write(reinterpret_cast<const char*>(layers.texels.data()), std::streamsize(layers.texels.size()));
  file.close();
  if (!file) throw InputError(path, "", "write failed (disk full?)");
}

TextureLayers readTextureLayers(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, "", "cannot open for reading");
  constexpr size_t kHeader = 12 + 3 * 4 + 8;  // magic, version, size, frames, levels, count
  std::string head(kHeader, '\0');
  file.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(file.gcount()));
  BinaryReader in(std::move(head), path, kLayersMagic, kBakeFileVersion);
  TextureLayers layers;
  layers.size = in.get<int32_t>();
  layers.frames = in.get<int32_t>();
  layers.levels = in.get<int32_t>();
  const uint64_t count = in.get<uint64_t>();
  if (layers.size < 1 || layers.size > 16384 || layers.frames < 1 || layers.frames > 4096 ||
      layers.levels < 1 || layers.levels > 16) {
    in.fail(12, "texture size " + std::to_string(layers.size) + ", frames " + std::to_string(layers.frames) +
                    " or levels " + std::to_string(layers.levels) + " out of range");
  }
  const uint64_t expected = uint64_t(layers.size) * uint64_t(layers.size) * uint64_t(layers.frames) * uint64_t(layers.levels);
  if (count != expected) in.fail(24, std::to_string(count) + " texels, header asks for " + std::to_string(expected));
  file.seekg(0, std::ios::end);
  const uint64_t length = uint64_t(file.tellg());
  if (length != kHeader + count) {
    in.fail(kHeader, std::to_string(length) + " bytes, expected " + std::to_string(kHeader + count) + " (truncated?)");
  }
  file.seekg(std::streamoff(kHeader));
  layers.texels.resize(count);
  file.read(reinterpret_cast<char*>(layers.texels.data()), std::streamsize(count));
  if (!file) in.fail(kHeader, "read failed");
  return layers;
}

std::string encodeScalarVolume(const ScalarVolume& volume) {
  BinaryWriter out(kVolumeMagic, kBakeFileVersion);
  out.put(volume.dims);
  out.put(volume.spacing);
  out.put(volume.origin);
  out.put(volume.direction);
  out.put(volume.suggestedIso);
  out.putArray(volume.values);
  return out.bytes();
}

ScalarVolume decodeScalarVolume(std::string bytes, const std::string& source) {
  BinaryReader in(std::move(bytes), source, kVolumeMagic, kBakeFileVersion);
  ScalarVolume volume;
  volume.source = source;
  volume.dims = in.get<Vec3i>();
  volume.spacing = in.get<Vec3d>();
  volume.origin = in.get<Vec3d>();
  volume.direction = in.get<Mat3d>();
  volume.suggestedIso = in.get<double>();
  if (volume.dims.minCoeff() < 2 || double(volume.dims.x()) * volume.dims.y() * volume.dims.z() > 4e9) {
    in.fail(12, "volume dimensions out of range");
  }
  volume.values = in.getArray<float>(volume.voxelCount());
  in.expectEnd();
  volume.validate();
  return volume;
}

double meanAbsDifference(const uint8_t* a, const uint8_t* b, size_t count) {
  uint64_t sum = 0;
  for (size_t i = 0; i < count; ++i) sum += uint64_t(std::abs(int(a[i]) - int(b[i])));
  return count ? double(sum) / double(count) : 0.0;
}

SeamMeasure measureSeam(const uint8_t* images, size_t count, int frames) {
  SeamMeasure m;
  if (frames < 2) return m;
  std::vector<double> steps;
  for (int f = 0; f + 1 < frames; ++f) {
    steps.push_back(meanAbsDifference(images + size_t(f) * count, images + size_t(f + 1) * count, count));
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  m.consecutive = steps[steps.size() / 2];
  m.seam = meanAbsDifference(images + size_t(frames - 1) * count, images, count);
  m.ratio = m.consecutive > 0 ? m.seam / m.consecutive : (m.seam > 0 ? INFINITY : 1.0);
  return m;
}

}  // namespace kinvis

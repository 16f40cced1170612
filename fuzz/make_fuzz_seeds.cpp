// Writes the seed corpora of the fuzz targets: small valid files of every format, made with
// kinvis's own writers where it has one (volumes, bake files) and by hand otherwise (meshes,
// requests). Usage: make_fuzz_seeds DIR; DIR/<target>/ gets the seeds of fuzz_<target>.
// Deterministic: the same files on every run (scripts/make-fuzz-seeds).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "kinvis/bake/bake_files.hpp"
#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/bake/track_file.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/study/answers.hpp"
#include "kinvis/volume/transfer_function.hpp"

namespace fs = std::filesystem;
using namespace kinvis;

namespace {

fs::path gOut;

void put(const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(gOut / target);
  std::ofstream(gOut / target / name, std::ios::binary) << bytes;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// A tetrahedron: 4 vertices, 4 faces.
const float kV[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kF[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

void meshes() {
  std::string obj = "# tetrahedron\n";
  for (auto& v : kV) obj += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  obj += "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n";
  for (auto& f : kF) obj += "f " + std::to_string(f[0] + 1) + "/1/1 " + std::to_string(f[1] + 1) + "/2/1 " + std::to_string(f[2] + 1) + "/3/1\n";
  put("mesh_obj", "tetra.obj", obj);
  put("mesh_obj", "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");

  std::string off = "OFF\n4 4 6\n";
  for (auto& v : kV) off += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (auto& f : kF) off += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  put("mesh_off", "tetra.off", off);

  std::string plyA = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (auto& v : kV) plyA += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (auto& f : kF) plyA += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  put("mesh_ply", "ascii.ply", plyA);
  std::string plyB = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (auto& v : kV) for (float c : v) append(plyB, c);
  for (auto& f : kF) {
    append(plyB, uint8_t(3));
    for (int i : f) append(plyB, int32_t(i));
  }
  put("mesh_ply", "binary.ply", plyB);

  std::string stlA = "solid tetra\n";
  std::string stlB(80, ' ');
  append(stlB, uint32_t(4));
  for (auto& f : kF) {
    stlA += " facet normal 0 0 0\n  outer loop\n";
    for (float c : {0.f, 0.f, 0.f}) append(stlB, c);
    for (int i : f) {
      stlA += "   vertex " + std::to_string(kV[i][0]) + " " + std::to_string(kV[i][1]) + " " + std::to_string(kV[i][2]) + "\n";
      for (float c : kV[i]) append(stlB, c);
    }
    stlA += "  endloop\n endfacet\n";
    append(stlB, uint16_t(0));
  }
  stlA += "endsolid tetra\n";
  put("mesh_stl", "ascii.stl", stlA);
  put("mesh_stl", "binary.stl", stlB);

  // glTF 2.0: positions (4 x vec3 float) then indices (12 x uint16), one buffer.
  std::string bin;
  for (auto& v : kV) for (float c : v) append(bin, c);
  for (auto& f : kF) for (int i : f) append(bin, uint16_t(i));
  const std::string json = std::string("{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],") +
      "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}]," +
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,1]}," +
      "{\"bufferView\":1,\"componentType\":5123,\"count\":12,\"type\":\"SCALAR\"}]," +
      "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},{\"buffer\":0,\"byteOffset\":48,\"byteLength\":24}],";
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string enc;
  for (size_t i = 0; i < bin.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(bin[i])) << 16;
    if (i + 1 < bin.size()) n |= uint32_t(uint8_t(bin[i + 1])) << 8;
    if (i + 2 < bin.size()) n |= uint32_t(uint8_t(bin[i + 2]));
    enc += b64[(n >> 18) & 63];
    enc += b64[(n >> 12) & 63];
    enc += i + 1 < bin.size() ? b64[(n >> 6) & 63] : '=';
    enc += i + 2 < bin.size() ? b64[n & 63] : '=';
  }
  put("mesh_gltf", "tetra.gltf", json + "\"buffers\":[{\"byteLength\":72,\"uri\":\"data:application/octet-stream;base64," + enc + "\"}]}");
  std::string glbJson = json + "\"buffers\":[{\"byteLength\":72}]}";
  while (glbJson.size() % 4) glbJson += ' ';
  std::string glb = "glTF";
  append(glb, uint32_t(2));
  append(glb, uint32_t(12 + 8 + glbJson.size() + 8 + bin.size()));
  append(glb, uint32_t(glbJson.size()));
  glb += "JSON" + glbJson;
  append(glb, uint32_t(bin.size()));
  glb += std::string("BIN\0", 4) + bin;
  put("mesh_glb", "tetra.glb", glb);
}

void volumes() {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=8"));
  const fs::path tmp = gOut / ".tmp";
  fs::create_directories(tmp);
  for (const char* ext : {"mha", "nrrd", "nii", "vtk"}) {
    writeImageVolume((tmp / (std::string("v.") + ext)).string(), v);
    put(std::string("volume_") + ext, std::string("sphere.") + ext, slurp(tmp / (std::string("v.") + ext)));
  }
  writeImageVolume((tmp / "v.nii.gz").string(), v, true);
  put("volume_nii_gz", "sphere.nii.gz", slurp(tmp / "v.nii.gz"));
  // Detached headers: the fuzz target's data file is data.raw (64 KiB), so the header names it.
  writeImageVolume((tmp / "v.mhd").string(), v);
  put("volume_mhd", "sphere.mhd",
      std::regex_replace(slurp(tmp / "v.mhd"), std::regex("ElementDataFile = .*"), "ElementDataFile = data.raw"));
  writeImageVolume((tmp / "v.nhdr").string(), v);
  put("volume_nhdr", "sphere.nhdr",
      std::regex_replace(slurp(tmp / "v.nhdr"), std::regex("data file: .*"), "data file: data.raw"));
  writeDicomSeries((tmp / "dicom").string(), v);
  put("volume_dicom", "slice0000.dcm", slurp(tmp / "dicom" / "slice0000.dcm"));
  // Compressed copies (encapsulated pixel data), so that the walk's RLE check and GDCM's decoders
  // are fuzzed too; gdcmconv is Debian's libgdcm-tools, installed with the other packages.
  if (std::system("command -v gdcmconv >/dev/null 2>&1") == 0) {
    for (const char* mode : {"rle", "jpegls", "jpeg", "j2k"}) {
      const fs::path out = tmp / (std::string("slice-") + mode + ".dcm");
      const std::string cmd = "gdcmconv --" + std::string(mode) + " '" + (tmp / "dicom" / "slice0000.dcm").string() +
                              "' '" + out.string() + "'";
      if (std::system(cmd.c_str()) == 0) put("volume_dicom", out.filename().string(), slurp(out));
    }
  }
  fs::remove_all(tmp);

  // Raw: the first line is the options (raw_volume_fuzz.cpp).
  struct Raw {
    const char* options;
    size_t bytes;
  };
  for (const Raw& r : {Raw{"4,4,4;u8;;0;little", 64}, Raw{"2,3,4;f32;1,1,2;0;big", 96},
                       Raw{"3,3,3;i16;0.5,0.5,0.5;16;little", 16 + 54}, Raw{"2,2,2;u16;;0;big", 16},
                       Raw{"2,2,2;u32;;0;little", 32}, Raw{"2,2,2;i32;;4;big", 36},
                       Raw{"2,2,1;f64;;0;little", 32}, Raw{"2,2,2;i8;;0;little", 8}}) {
    std::string s = std::string(r.options) + "\n";
    for (size_t i = 0; i < r.bytes; ++i) s += char(i < 16 && std::strstr(r.options, "f") ? 0 : i * 37);
    put("volume_raw", std::string(r.options).substr(0, std::string(r.options).find(';', 6)) + ".raw", s);
  }
}

void texts() {
  for (const std::string& name : TransferFunction::presetNames())
    put("transfer_function", name + ".tf", TransferFunction::preset(name).toText());
  put("transfer_function", "weights.ptf", "# scalar weight\n0.2 0\n0.3 1\n0.4 0\n");
  put("transfer_function", "absolute.tf", "# scalar r g b a\n10 0 0 0 0\n20 1 0.5 0.2 0.8\n30 1 1 1 1\n");

  const std::string h = answersCsvHeader() + "\n";
  put("answers_csv", "results.csv", h + "1,abc,1,0,torus,kinetic,max,100,120,0.5,0.25,2310,0\n" +
                                        "1,abc,2,1,sphere,static,min,,,,,5000,1\n");
  put("answers_csv", "empty.csv", h);

  put("preset", "viewer.toml",
      "input = \"builtin:torus\"\n[simulation]\nparticles = 2000\nseed = 1\nspeed = 0.0069\nlifetime = 400.0\n"
      "flock-radius = 2.5\nrepel-radius = 1.5\n[rules]\nenabled = [\"pcd\", \"flock\", \"repel\", \"density\"]\n"
      "[rules.flock]\nk = 0.3\n[camera]\neye = [3.1, 1.2, 2.2]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\n"
      "fov = 30.0\n[appearance]\ncolor = \"direction+lighting\"\nshape = \"stroke\"\nparticle-size = 3.0\n"
      "[render]\nsize = \"1280x720\"\n");
  put("preset", "small.toml", "particles = 100\nsteps = 10\n");

  put("bake_manifest", "surface.json",
      "{\"version\":1,\"kind\":\"surface\",\"files\":{\"tracks.bin\":64,\"volume.bin\":0},"
      "\"input\":\"builtin:sphere\",\"loop\":{\"frames\":8,\"steps_per_frame\":2}}");
  put("bake_manifest", "volume.json", "{\"version\":1,\"kind\":\"volume\",\"files\":{\"volume.bin\":0}}");

  const std::string csv = "1,abc,1,0,torus,kinetic,max,100,120,0.5,0.25,2310,0\n";
  const std::string body = h + csv;
  put("study_http", "get.txt", "GET / HTTP/1.1\r\nHost: localhost\r\n\r\n");
  put("study_http", "range.txt", "GET /stimuli/clip.webm HTTP/1.1\r\nRange: bytes=100-199\r\n\r\n");
  put("study_http", "head.txt", "HEAD /stimuli/clip.webm HTTP/1.1\r\nRange: bytes=4000-\r\n\r\n");
  put("study_http", "post.txt", "POST /results?participant=3&session=s-1 HTTP/1.1\r\nContent-Type: text/csv\r\n"
                                "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body);
  put("study_http", "escape.txt", "GET /stimuli%2Fclip.webm?x=%41+b HTTP/1.1\r\n\r\n");
}

void bakeFiles() {
  LoopedSequence loop;
  loop.frames = 2;
  loop.stepsPerFrame = 3;
  loop.frameStart = {0, 2, 4};
  for (int f = 0; f < 2; ++f)
    for (uint32_t id = 1; id <= 2; ++id) {
      LoopSample s{};
      s.x = 0.1f * id, s.y = 0.2f, s.z = 0.3f * f;
      s.dx = 1, s.nz = 1, s.face = int32_t(id), s.u = 0.25f, s.v = 0.5f, s.id = id, s.age = float(f);
      loop.samples.push_back(s);
    }
  loop.particleCount = 2;
  put("bake_tracks", "tracks.bin", encodeTracks(loop));

  AtlasMesh mesh;
  mesh.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  mesh.normals = {Vec3f(0, 0, 1), Vec3f(0, 0, 1), Vec3f(0, 0, 1)};
  mesh.uv = {Vec2f(0, 0), Vec2f(1, 0), Vec2f(0, 1)};
  mesh.triangles = {{0, 1, 2}};
  put("bake_atlas_mesh", "atlas-mesh.bin", encodeAtlasMesh(mesh));

  SurfaceTextureImage image;
  image.size = 16;
  image.texels.resize(256);
  for (size_t i = 0; i < 256; ++i) image.texels[i] = uint8_t(i);
  put("bake_surface_texture", "surface-texture.bin", encodeSurfaceTexture(image));

  TextureLayers layers;
  layers.size = 16, layers.frames = 2, layers.levels = 2;
  layers.texels.resize(2 * 2 * 256);
  for (size_t i = 0; i < layers.texels.size(); ++i) layers.texels[i] = uint8_t(i * 3);
  const fs::path tmp = gOut / ".tmp-layers.bin";
  writeTextureLayers(layers, tmp.string());
  put("bake_texture_layers", "surface-frames.bin", slurp(tmp));
  fs::remove(tmp);

  put("bake_volume_bin", "volume.bin", encodeScalarVolume(makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=8"))));

  const Vec3i dims(8, 8, 8);
  std::vector<uint8_t> frames(size_t(dims.prod()) * 8);
  for (size_t i = 0; i < frames.size(); ++i) frames[i] = uint8_t((i * 13) ^ (i >> 5));
  for (int ratio : {1, 4}) {
    TemporalCodecOptions options;
    options.ratio = ratio;
    options.blockFrames = 4;
    std::ostringstream out;
    writeEncodedSequence(encodeVolumeSequence(frames.data(), dims, 8, options), out);
    put("bake_temporal_codec", "ratio" + std::to_string(ratio) + ".kvtc", out.str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds DIR\n");
    return 2;
  }
  gOut = argv[1];
  fs::create_directories(gOut);
  meshes();
  volumes();
  texts();
  bakeFiles();
  return 0;
}

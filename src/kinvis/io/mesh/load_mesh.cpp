#include "kinvis/io/load_mesh.hpp"

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/io/mesh/file_order.hpp"
#include "kinvis/io/mesh/preflight.hpp"
#include "kinvis/mesh/mesh_info.hpp"
#include "kinvis/mesh/spatial_order.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {

namespace {

const std::vector<std::string> kMeshExtensions = {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"};

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// What assimp may open for a mesh file: regular files only (a glTF buffer named "fifo", a FIFO,
// blocked the program forever: assimp's check that a file exists opens it), and for an OBJ the
// file itself, never its material library. kinvis uses no materials, and a .mtl with a slip in
// it ("Kd 1 0", "Tf" without values) made assimp refuse the whole mesh ("Cannot parse string ""
// as a real number"), `mtllib .` with "File read error". assimp goes on without a file it cannot
// open, or says which it missed.
// A glTF names its buffers by URI, percent-encoded ("my%20scan.bin" for "my scan.bin", as
// exporters write a name with a blank); assimp looked for the encoded name and refused the file.
// `served`, where given, is what assimp reads for the mesh file itself in place of its bytes
// (meshio::plyAsAssimpReadsIt); it must outlive the import.
class MeshFileSystem : public Assimp::DefaultIOSystem {
 public:
  MeshFileSystem(std::string path, bool onlyItself, const std::string* served)
      : path_(std::move(path)), onlyItself_(onlyItself), served_(served) {}
  bool Exists(const char* file) const override { return !resolve(file).empty(); }  // assimp's own opens the file
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    const std::string found = resolve(file);
    if (found.empty()) return nullptr;
    std::error_code ec;
    if (served_ && std::filesystem::equivalent(found, path_, ec))
      return new Assimp::MemoryIOStream(reinterpret_cast<const uint8_t*>(served_->data()), served_->size());
    return DefaultIOSystem::Open(found.c_str(), mode);
  }

 private:
  // The file assimp may open for `file` (as named, else percent-decoded), or "" for none.
  std::string resolve(const std::string& file) const {
    for (const std::string& name : {file, percentDecoded(file)}) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(name, ec) && (!onlyItself_ || std::filesystem::equivalent(name, path_, ec)))
        return name;
    }
    return "";
  }
  static std::string percentDecoded(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
      const auto hex = [&](size_t k) { return k < s.size() && std::isxdigit(static_cast<unsigned char>(s[k])); };
      if (s[i] == '%' && hex(i + 1) && hex(i + 2)) {
        out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
        i += 2;
      } else {
        out += s[i];
      }
    }
    return out;
  }
  std::string path_;
  bool onlyItself_;
  const std::string* served_;
};

std::string readAll(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path, "", "file not found; expected a mesh file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "not a regular file; expected a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw InputError(path, "", "file is empty; expected a mesh");
  return bytes;
}

// Appends the triangles of every mesh under node, in world space (node transforms composed).
// Corner UVs (channel 0) are kept only while every mesh met so far has them (uvsComplete).
void collect(const std::string& path, const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, TriMesh& out,
             size_t& skippedPrimitives, bool& uvsComplete) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int32_t base = out.vertexCount();
    const aiVector3D* texcoords = mesh.mTextureCoords[0];
    if (!texcoords) uvsComplete = false;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = world * mesh.mVertices[v];
      out.positions.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {  // points and lines carry no surface
        ++skippedPrimitives;
        continue;
      }
      std::array<int32_t, 3> t;
      for (int k = 0; k < 3; ++k) {
        const unsigned i = face.mIndices[k];
        if (i >= mesh.mNumVertices)
          throw InputError(path, "face " + std::to_string(f),
                           "vertex index " + std::to_string(i) + " out of range");
        t[k] = base + int32_t(i);
      }
      out.triangles.push_back(t);
      if (uvsComplete) {
        std::array<Vec2f, 3> uv;
        for (int k = 0; k < 3; ++k) uv[k] = Vec2f(texcoords[face.mIndices[k]].x, texcoords[face.mIndices[k]].y);
        out.cornerUvs.push_back(uv);
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(path, scene, *node.mChildren[c], world, out, skippedPrimitives, uvsComplete);
}

}  // namespace

bool isMeshPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return std::find(kMeshExtensions.begin(), kMeshExtensions.end(), ext) != kMeshExtensions.end();
}

TriMesh loadMeshFile(const std::string& path, CleanReport* cleanReport) {
  if (!isMeshPath(path))
    throw InputError(path, "", "unknown mesh file extension '" + lowerExtension(path) +
                                   "'; expected .obj, .ply, .off, .stl, .gltf or .glb");
  std::string bytes = readAll(path);
  const std::string ext = lowerExtension(path);
  meshio::FileVertexList fileVertices;
  std::optional<std::string> served;
  if (ext == ".ply") {
    const meshio::PlyHeader ply = meshio::checkPlyLength(path, bytes);
    fileVertices.declared = ply.vertices;
    served = meshio::plyAsAssimpReadsIt(bytes, ply);
  }
  if (ext == ".stl") meshio::checkStlLength(path, bytes);
  if (ext == ".off") fileVertices.declared = meshio::checkOff(path, bytes);
  if (ext == ".obj") fileVertices.positions = meshio::readObjVertices(path, bytes);
  std::optional<uint64_t> gltfTriangles;
  if (ext == ".glb") meshio::checkGlb(path, bytes), gltfTriangles = meshio::checkGlbJson(path, bytes);
  if (ext == ".gltf") gltfTriangles = meshio::checkGltf(path, bytes);

  Assimp::Importer importer;
  importer.SetIOHandler(new MeshFileSystem(path, ext == ".obj", served ? &*served : nullptr));  // the importer owns it
  // Positions and UVs only: normals would keep STL facets from welding (trap 6). UV seams split
  // vertices here, but cleanMesh welds positions afterwards and UVs stay per corner.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                         aiComponent_COLORS |
                                                         aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                         aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                         aiComponent_CAMERAS | aiComponent_MATERIALS);
  // No aiProcess_JoinIdenticalVertices: it renumbers vertices (trap 12) and merges within an
  // absolute epsilon; cleanMesh welds bit-identical positions and keeps the file's order.
  const unsigned flags = aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_RemoveComponent;
  // From the path, not memory, so a .gltf's external buffers and an .obj's .mtl resolve.
  const aiScene* scene = importer.ReadFile(path, flags);
  std::string().swap(bytes);  // the file's bytes are assimp's now: not held beside the mesh
  served.reset();             // (assimp opens the file once)
  if (!scene) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unreadable";
    if (why.find("mNumMeshes is 0") != std::string::npos)
      throw InputError(path, "", "no triangles found; expected a triangle mesh");
    throw InputError(path, "", "cannot read mesh: " + why);
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
    throw InputError(path, "", "incomplete scene; expected a triangle mesh");
  if (gltfTriangles) {
    uint64_t read = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
      for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f) read += scene->mMeshes[m]->mFaces[f].mNumIndices == 3;
    meshio::checkGltfTriangles(path, *gltfTriangles, read);
  }

  TriMesh mesh;
  size_t skipped = 0;
  bool uvsComplete = true;
  collect(path, *scene, *scene->mRootNode, aiMatrix4x4(), mesh, skipped, uvsComplete);
  importer.FreeScene();  // nor assimp's scene
  if (!uvsComplete && !mesh.cornerUvs.empty()) {
    log::debug(path + ": some parts have no texture coordinates; ignoring the file's UVs");
  }
  if (!uvsComplete) mesh.cornerUvs.clear();
  if (skipped > 0) log::debug(path + ": ignored " + std::to_string(skipped) + " points/lines");
  validateMesh(mesh, path);
  mesh.vertexOfFileVertex = meshio::fileVertexMap(path, ext, mesh.positions, fileVertices);

  CleanOptions options;
  options.dropUnused = true;
  options.degenerateArea = 1e-12;
  const CleanReport report = cleanMesh(mesh, options);
  if (cleanReport) *cleanReport = report;
  if (report.droppedDegenerate > 0)
    log::warning(path + ": dropped " + std::to_string(report.droppedDegenerate) +
                 " degenerate triangle(s)");
  if (mesh.triangles.empty())
    throw InputError(path, "", "no non-degenerate triangles; expected a triangle mesh");
  warnIfCoordinatesCoarse(mesh, path);
  orientAsNeighbours(mesh, path);
  // Memory order from the surface, not the file (issue 19): a file in random order simulates as
  // fast as a well-ordered one, and any order of the same surface gives the same results.
  // vertexOfFileVertex keeps per-vertex output in the file's order.
  reorderSpatially(mesh);
  log::debug(path + ": " + std::to_string(mesh.vertexCount()) + " vertices, " +
             std::to_string(mesh.faceCount()) + " triangles");
  return mesh;
}

TriMesh loadMesh(const std::string& spec, CleanReport* report) {
  if (report) *report = CleanReport{};
  if (isBuiltinSpec(spec)) return makeBuiltinMesh(parseBuiltinSpec(spec));
  return loadMeshFile(spec, report);
}

}  // namespace kinvis

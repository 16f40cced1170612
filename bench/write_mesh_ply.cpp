// write_mesh_ply MESH OUT.ply [--shuffle SEED]: writes a mesh (a file or builtin:NAME) as binary
// little-endian PLY, in its own order or with vertices and faces in a random order (as many
// exported and scanned meshes are stored). For the benchmarks of docs/PERFORMANCE.md: the same
// surface in two memory orders.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "kinvis/io/load_mesh.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 5 && std::strcmp(argv[3], "--shuffle") == 0)) {
    std::fprintf(stderr, "usage: write_mesh_ply MESH OUT.ply [--shuffle SEED]\n");
    return 2;
  }
  const kinvis::TriMesh mesh = kinvis::loadMesh(argv[1]);
  const size_t nv = mesh.positions.size(), nf = mesh.triangles.size();
  std::vector<int32_t> vertexAt(nv), faceAt(nf);  // file position -> mesh index
  std::iota(vertexAt.begin(), vertexAt.end(), 0);
  std::iota(faceAt.begin(), faceAt.end(), 0);
  if (argc == 5) {
    std::mt19937_64 rng(std::strtoull(argv[4], nullptr, 10));
    std::shuffle(vertexAt.begin(), vertexAt.end(), rng);
    std::shuffle(faceAt.begin(), faceAt.end(), rng);
  }
  std::vector<int32_t> fileIndex(nv);
  for (size_t i = 0; i < nv; ++i) fileIndex[vertexAt[i]] = int32_t(i);
  std::ofstream out(argv[2], std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << nv
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << nf
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < nv; ++i) out.write(reinterpret_cast<const char*>(mesh.positions[vertexAt[i]].data()), 12);
  for (size_t i = 0; i < nf; ++i) {
    const unsigned char three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    for (int32_t v : mesh.triangles[faceAt[i]]) out.write(reinterpret_cast<const char*>(&fileIndex[v]), 4);
  }
  return out ? 0 : 1;
}

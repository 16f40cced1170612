#include "kinvis/data/builtin_meshes.hpp"

#include <algorithm>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_mesh_parts.hpp"

namespace kinvis {

namespace builtin {

TriMesh gridMesh(int nu, int nv, bool wrapU, bool wrapV,
                 const std::function<Vec3d(int, int)>& pos,
                 const std::function<bool(int, int)>& flip) {
  const int pu = wrapU ? nu : nu + 1, pv = wrapV ? nv : nv + 1;
  TriMesh mesh;
  mesh.positions.reserve(size_t(pu) * pv);
  for (int j = 0; j < pv; ++j)
    for (int i = 0; i < pu; ++i) mesh.positions.push_back(pos(i, j).cast<float>());
  auto id = [&](int i, int j) { return int32_t((j % pv) * pu + (i % pu)); };
  mesh.triangles.reserve(size_t(2) * nu * nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (flip && flip(i, j)) {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      } else {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      }
    }
  return mesh;
}

double signedVolume(const TriMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                c = mesh.positions[t[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

}  // namespace builtin

const std::vector<std::string>& builtinMeshNames() {
  static const std::vector<std::string> names = {"sphere", "ellipsoid", "capsule", "torus",
                                                 "cylinder", "plane", "sheets", "heightfield"};
  return names;
}

bool isBuiltinMeshName(const std::string& name) {
  const auto& names = builtinMeshNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

TriMesh makeBuiltinMesh(const BuiltinSpec& spec) {
  if (spec.name == "sphere") return builtin::makeSphere(spec);
  if (spec.name == "ellipsoid") return builtin::makeEllipsoid(spec);
  if (spec.name == "capsule") return builtin::makeCapsule(spec);
  if (spec.name == "torus") return builtin::makeTorus(spec);
  if (spec.name == "cylinder") return builtin::makeCylinder(spec);
  if (spec.name == "plane") return builtin::makePlane(spec);
  if (spec.name == "sheets") return builtin::makeSheets(spec);
  if (spec.name == "heightfield") return builtin::makeHeightfield(spec);
  std::string list;
  for (const auto& n : builtinMeshNames()) list += (list.empty() ? "" : ", ") + n;
  throw InputError(spec.text, "", "unknown builtin mesh '" + spec.name + "'; expected one of " + list);
}

}  // namespace kinvis

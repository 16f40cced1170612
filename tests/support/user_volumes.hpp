#pragma once
// Small volumes like our users' scans (issue 14 "Test data like users'"), made in the test so no
// binary fixture is committed: an 8-bit MRI-like head with noise and a bias field, a float CT-like
// volume with a thin bone shell, and a binary label map with slices twice as thick as the pixels.
// Each comes with the isovalue a user would pick and is written through a real file format.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "kinvis/io/load_volume.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis::test {

/// A user-like volume, how it is stored, and the isovalue of its main surface.
struct UserVolume {
  std::string name;     ///< short label for messages
  ScalarVolume volume;  ///< the samples as the file holds them
  double iso = 0;       ///< the surface a user would look at
  std::string path;     ///< the file written by writeUserVolume
  std::string options;  ///< extra command-line options the file needs (raw: --dims --type --spacing)
};

namespace detail {
/// Signed distance to an ellipsoid with semi-axes r (approximate: exact on the axes).
inline double ellipsoid(const Vec3d& p, const Vec3d& r) {
  return (p.cwiseQuotient(r).norm() - 1.0) * r.minCoeff();
}
}  // namespace detail

/// An MRI-like T1 head, n^3, values 0..255 (8-bit): background with noise, bright scalp, dark
/// skull, grey brain with dark ventricles, a nose in front (anterior = -y in the LPS world). A bias
/// field scales intensities by 0.8-1.2 across the head, and Rician-like noise of sigma 6 is added.
/// Stored RAS-style (direction diag(-1, -1, 1)), as many NIfTI files are.
inline UserVolume mriHead(int n = 64, uint64_t seed = 7) {
  UserVolume u;
  u.name = "mri-head";
  ScalarVolume& v = u.volume;
  v.dims = Vec3i(n, n, n);
  v.spacing = Vec3d::Constant(200.0 / n);  // a 200 mm field of view
  v.direction = Vec3d(-1, -1, 1).asDiagonal();
  v.origin = Vec3d(100, 100, -100);
  v.source = "mri-head";
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 6.0);
  v.values.resize(v.voxelCount());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3d w = v.worldFromIndex(Vec3d(i, j, k));  // mm, LPS, centre at 0
        const double head = detail::ellipsoid(w, Vec3d(70, 85, 80));
        const double nose = detail::ellipsoid(w - Vec3d(0, -80, -5), Vec3d(12, 18, 22));
        const double outer = std::min(head, nose);
        double s = 0;
        if (outer < 0) s = 180;                              // scalp
        if (head < -8) s = 45;                               // skull
        if (head < -16) s = 115;                             // brain
        if (detail::ellipsoid(w - Vec3d(0, 5, 5), Vec3d(12, 25, 12)) < 0) s = 40;  // ventricles
        const double bias = 1.0 + 0.2 * std::tanh((w.x() + 0.5 * w.z()) / 80.0);
        const double re = s * bias + noise(rng), im = noise(rng);
        v.values[v.linear(i, j, k)] = float(std::clamp(std::round(std::hypot(re, im)), 0.0, 255.0));
      }
  u.iso = 90;  // the skin
  return u;
}

/// A CT-like volume in float Hounsfield units, n^3: air -1000, soft tissue 40 in a sphere, a
/// thin (about two voxels) bone shell of 1200 inside it, brain 30, noise of sigma 20.
inline UserVolume ctShell(int n = 48, uint64_t seed = 3) {
  UserVolume u;
  u.name = "ct-shell";
  ScalarVolume& v = u.volume;
  v.dims = Vec3i(n, n, n);
  v.spacing = Vec3d(0.8, 0.8, 0.8);
  v.direction = Eigen::AngleAxisd(0.3, Vec3d(0, 0, 1)).toRotationMatrix();  // a tilted gantry
  v.origin = -(v.direction * Vec3d::Constant(0.4 * (n - 1)));                // centred on the world origin
  v.source = "ct-shell";
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 20.0);
  const double r = 0.4 * (n - 1);
  v.values.resize(v.voxelCount());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3d w = v.worldFromIndex(Vec3d(i, j, k));
        const double body = detail::ellipsoid(w, Vec3d(0.85, 0.8, 0.9) * r);
        const double bone = detail::ellipsoid(w, Vec3d(0.62, 0.58, 0.66) * r);
        double s = -1000;
        if (body < 0) s = 40;
        if (bone < 0) s = 1200;
        if (bone < -1.6) s = 30;  // two voxels of 0.8
        v.values[v.linear(i, j, k)] = float(s + noise(rng));
      }
  u.iso = 400;  // the bone
  return u;
}

/// A binary label map (0 outside, 1 in an organ-like blob), u8, n x n x n/2 with spacing
/// (1, 1, 2): slices twice as thick as the pixels, as segmentations often are.
inline UserVolume labelMap(int n = 48) {
  UserVolume u;
  u.name = "label-map";
  ScalarVolume& v = u.volume;
  v.dims = Vec3i(n, n, n / 2);
  v.spacing = Vec3d(1, 1, 2);
  v.source = "label-map";
  const Vec3d centre = 0.5 * Vec3d(n - 1, n - 1, 2.0 * (n / 2 - 1));
  v.values.resize(v.voxelCount());
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3d w = v.worldFromIndex(Vec3d(i, j, k)) - centre;
        const double body = detail::ellipsoid(w, Vec3d(0.38, 0.28, 0.36) * n);
        const double lobe = detail::ellipsoid(w - Vec3d(0.18, 0.12, 0.05) * n, Vec3d(0.16, 0.14, 0.16) * n);
        v.values[v.linear(i, j, k)] = std::min(body, lobe) < 0 ? 1.0f : 0.0f;
      }
  u.iso = 0.5;
  return u;
}

/// Writes u.volume to `dir`: the MRI head as NIfTI (.nii.gz), the CT as NRRD (space directions),
/// the label map as headerless raw u8 (with the --dims --type --spacing a user would give).
inline void writeUserVolume(UserVolume& u, const std::string& dir) {
  if (u.name == "label-map") {
    u.path = dir + "/" + u.name + ".raw";
    std::vector<uint8_t> bytes(u.volume.values.size());
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = uint8_t(u.volume.values[i]);
    std::ofstream(u.path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    const Vec3i d = u.volume.dims;
    u.options = "--dims " + std::to_string(d.x()) + "," + std::to_string(d.y()) + "," + std::to_string(d.z()) +
                " --type u8 --spacing 1,1,2";
    return;
  }
  u.path = dir + "/" + u.name + (u.name == "mri-head" ? ".nii.gz" : ".nrrd");
  writeImageVolume(u.path, u.volume, u.name == "mri-head");
}

/// The three kinds, written to `dir`.
inline std::vector<UserVolume> userVolumes(const std::string& dir) {
  std::vector<UserVolume> all = {mriHead(), ctShell(), labelMap()};
  for (UserVolume& u : all) writeUserVolume(u, dir);
  return all;
}

}  // namespace kinvis::test

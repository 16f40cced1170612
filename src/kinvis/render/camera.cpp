#include "kinvis/render/camera.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/render/default_view.hpp"

namespace kinvis {

namespace {
constexpr float kDeg = float(M_PI / 180.0);

// Reference axes of the orbit: r (azimuth 0) and s = up x r, both perpendicular to up.
void orbitBasis(const Vec3f& up, Vec3f& r, Vec3f& s) {
  Vec3f ref = std::abs(up.z()) < 0.9f ? Vec3f(0, 0, 1) : Vec3f(0, -1, 0);
  r = (ref - ref.dot(up) * up).normalized();
  s = up.cross(r);
}
}  // namespace

Vec3f Camera::eye() const {
  Vec3f r, s;
  orbitBasis(up, r, s);
  const float az = azimuthDeg * kDeg, el = elevationDeg * kDeg;
  return target + distance * (std::cos(el) * (std::cos(az) * r + std::sin(az) * s) +
                              std::sin(el) * up);
}

void Camera::fitToBox(const Box3& box, float aspect, float distanceScale) {
  const float radius = box.empty() ? 1.0f : std::max(0.5f * box.diagonal(), 1e-6f);
  target = box.empty() ? Vec3f::Zero() : box.center();
  const float halfFovy = 0.5f * fovyDeg * kDeg;
  const float halfFovx = std::atan(std::tan(halfFovy) * aspect);
  const float halfFov = std::min(halfFovy, halfFovx);
  distance = distanceScale * 1.02f * radius / std::sin(halfFov);
  nearPlane = std::max(distance - 1.5f * radius, 0.01f * distance);
  farPlane = distance + 1.5f * radius;
}

void Camera::lookAt(const Vec3f& eyePos, const Vec3f& targetPos, const Vec3f& upDir) {
  up = upDir.normalized();
  target = targetPos;
  const Vec3f v = eyePos - targetPos;
  distance = v.norm();
  Vec3f r, s;
  orbitBasis(up, r, s);
  elevationDeg = std::asin(std::clamp(v.dot(up) / distance, -1.0f, 1.0f)) / kDeg;
  azimuthDeg = std::atan2(v.dot(s), v.dot(r)) / kDeg;
}

CameraView Camera::view(int width, int height) const {
  CameraView out;
  out.width = width;
  out.height = height;
  out.eye = eye();
  const Vec3f f = (target - out.eye).normalized();
  Vec3f upHint = up;
  if (std::abs(f.dot(upHint)) > 0.999f) {
    // Looking along up (a top or bottom view): the limit of the orbit's screen up as the
    // elevation reaches +-90, cos(el) up - sin(el) h, h the azimuth's horizontal direction.
    Vec3f r, s;
    orbitBasis(up, r, s);
    const float az = azimuthDeg * kDeg, el = elevationDeg * kDeg;
    upHint = std::cos(el) * up - std::sin(el) * (std::cos(az) * r + std::sin(az) * s);
  }
  const Vec3f side = f.cross(upHint).normalized();
  const Vec3f u = side.cross(f);
  Mat4f v = Mat4f::Identity();
  v.block<1, 3>(0, 0) = side.transpose();
  v.block<1, 3>(1, 0) = u.transpose();
  v.block<1, 3>(2, 0) = -f.transpose();
  v(0, 3) = -side.dot(out.eye);
  v(1, 3) = -u.dot(out.eye);
  v(2, 3) = f.dot(out.eye);
  out.viewFromWorld = v;

  const float aspect = float(width) / float(height);
  const float t = std::tan(0.5f * fovyDeg * kDeg);
  const float n = nearPlane, fa = farPlane;
  Mat4f p = Mat4f::Zero();
  p(0, 0) = 1.0f / (aspect * t);
  p(1, 1) = 1.0f / t;
  p(2, 2) = -(fa + n) / (fa - n);
  p(2, 3) = -2.0f * fa * n / (fa - n);
  p(3, 2) = -1.0f;
  out.clipFromView = p;

  // Key light from the upper left of the viewer, fixed to the camera so an orbit stays lit.
  out.lightDirView = Vec3f(-0.35f, 0.55f, 1.0f).normalized();
  out.lightDirWorld = v.block<3, 3>(0, 0).transpose() * out.lightDirView;
  out.worldPerPixel = 2.0f * distance * t / float(height);
  return out;
}

void applyCameraSpec(Camera& camera, const std::string& spec, const Box3& box, float aspect,
                     ViewConvention convention) {
  if (spec.empty()) return;
  const std::string expected =
      "expected a comma list of a view name (" + namedViewList(convention) +
      "), az=DEG, el=DEG, dist=SCALE, fov=DEG, up=X,Y,Z, eye=X,Y,Z, target=X,Y,Z";
  std::optional<NamedView> named;
  // Tokens: "key=value" starts a key; bare numbers extend the previous key's vector.
  std::map<std::string, std::vector<float>> values;
  std::string key;
  size_t start = 0;
  while (start <= spec.size()) {
    size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    std::string token = spec.substr(start, end - start);
    start = end + 1;
    const size_t eq = token.find('=');
    if (eq != std::string::npos) {
      key = token.substr(0, eq);
      token = token.substr(eq + 1);
      if (values.count(key)) throw ParameterError("camera", key, "given twice; " + expected);
      values[key];
    }
    char* endp = nullptr;
    const float x = std::strtof(token.c_str(), &endp);
    const bool number = !token.empty() && *endp == '\0' && std::isfinite(x);
    if (eq == std::string::npos && !number && !token.empty() &&
        std::isalpha(static_cast<unsigned char>(token[0]))) {
      const std::optional<NamedView> view = namedView(token, convention);  // throws for anatomy
      if (!view) throw ParameterError("camera", "", "unknown view '" + token + "'; " + expected);
      if (named)
        throw ParameterError("camera", "", "a second view name '" + token + "'; " + expected);
      named = view;
      continue;
    }
    if (key.empty()) throw ParameterError("camera", "", "bad spec '" + spec + "'; " + expected);
    if (!number) throw ParameterError("camera", key, "'" + token + "' is not a number; " + expected);
    values[key].push_back(x);
  }
  auto scalar = [&](const char* name, float& out) {
    auto it = values.find(name);
    if (it == values.end()) return false;
    if (it->second.size() != 1) throw ParameterError("camera", name, "needs one number; " + expected);
    out = it->second[0];
    values.erase(it);
    return true;
  };
  auto vector3 = [&](const char* name, Vec3f& out) {
    auto it = values.find(name);
    if (it == values.end()) return false;
    if (it->second.size() != 3) throw ParameterError("camera", name, "needs X,Y,Z; " + expected);
    out = Vec3f(it->second[0], it->second[1], it->second[2]);
    values.erase(it);
    return true;
  };
  float dist = 1.0f, fov = camera.fovyDeg;
  Vec3f up = camera.up, eye, target = box.empty() ? Vec3f::Zero() : box.center();
  const bool hasUp = vector3("up", up);
  if (hasUp && !(up.norm() > 0)) throw ParameterError("camera", "up", "must not be zero");
  if (hasUp) camera.up = up.normalized();
  if (scalar("fov", fov)) {
    if (!(fov > 1 && fov < 170)) throw ParameterError("camera", "fov", "must be in (1, 170) degrees");
    camera.fovyDeg = fov;
  }
  if (named) camera.azimuthDeg = named->azimuthDeg, camera.elevationDeg = named->elevationDeg;
  scalar("az", camera.azimuthDeg);
  scalar("el", camera.elevationDeg);
  if (scalar("dist", dist) && !(dist > 0))
    throw ParameterError("camera", "dist", "must be > 0 (a multiple of the fitted distance)");
  const bool hasTarget = vector3("target", target);
  const bool hasEye = vector3("eye", eye);
  if (!values.empty())
    throw ParameterError("camera", values.begin()->first, "unknown key; " + expected);
  camera.fitToBox(box, aspect, dist);
  if (hasEye) {
    if ((eye - target).norm() <= 0) throw ParameterError("camera", "eye", "must differ from target");
    camera.lookAt(eye, target, camera.up);
    const float radius = box.empty() ? 1.0f : 0.5f * box.diagonal();
    const float far = (eye - (box.empty() ? target : box.center())).norm() + 1.5f * radius;
    camera.farPlane = far;
    camera.nearPlane = std::max(0.001f * far, far - 3.0f * radius);
  } else if (hasTarget) {
    camera.target = target;
  }
}

}  // namespace kinvis

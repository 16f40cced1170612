#include "kinvis/volume/transfer_function.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis {

TransferFunction::TransferFunction(std::vector<Point> points, bool relative)
    : points_(std::move(points)), relative_(relative) {}

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

TransferFunction TransferFunction::parse(const std::string& text, const std::string& source) {
  // A UTF-8 byte order mark, as editors on Windows save a text file, is not part of the first line.
  const std::string bom = "\xEF\xBB\xBF";
  std::istringstream in(text.rfind(bom, 0) == 0 ? text.substr(bom.size()) : text);
  std::string raw;
  std::vector<Point> points;
  bool relative = false;
  int columns = 0, lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string where = "line " + std::to_string(lineNo);
    std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    if (line.rfind("kinvis-tf", 0) == 0) {
      if (!points.empty() || trim(line.substr(9)) != "1")
        throw InputError(source, where, "expected 'kinvis-tf 1' before the first control point");
      continue;
    }
    if (line == "relative" || line == "absolute") {
      if (!points.empty())
        throw InputError(source, where, "expected '" + line + "' before the first control point");
      relative = line == "relative";
      continue;
    }
    std::istringstream row(line);
    std::vector<double> v;
    std::string token;
    while (row >> token) {
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || !std::isfinite(x))
        throw InputError(source, where, "expected a finite number, got '" + token + "'");
      v.push_back(x);
    }
    if (v.size() != 2 && v.size() != 5)
      throw InputError(source, where, "expected 'scalar weight' or 'scalar r g b a', got " +
                                          std::to_string(v.size()) + " numbers");
    if (columns != 0 && int(v.size()) != columns)
      throw InputError(source, where, "expected " + std::to_string(columns) +
                                          " numbers like the rows above");
    columns = int(v.size());
    if (!points.empty() && v[0] < points.back().scalar)
      throw InputError(source, where, "expected scalars in non-decreasing order");
    for (size_t c = 1; c < v.size(); ++c)
      if (v[c] < 0 || v[c] > 1)
        throw InputError(source, where, "expected colour/weight values in [0, 1]");
    if (relative && (v[0] < 0 || v[0] > 1))
      throw InputError(source, where, "expected a relative scalar in [0, 1]");
    Point p{v[0], columns == 2 ? Vec4f::Constant(float(v[1]))
                               : Vec4f(float(v[1]), float(v[2]), float(v[3]), float(v[4]))};
    points.push_back(p);
  }
  if (points.empty())
    throw InputError(source, "line " + std::to_string(lineNo), "expected at least one control point");
  TransferFunction tf(std::move(points), relative);
  tf.weightsOnly_ = columns == 2;
  return tf;
}

TransferFunction TransferFunction::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the transfer function file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

std::string TransferFunction::toText() const {
  ClassicOStream out;
  out.precision(9);
  out << "kinvis-tf 1\n" << (relative_ ? "relative\n" : "absolute\n");
  for (const Point& p : points_) {
    out << p.scalar;
    if (weightsOnly_)
      out << ' ' << p.rgba.w();
    else
      for (int c = 0; c < 4; ++c) out << ' ' << p.rgba[c];
    out << '\n';
  }
  return out.str();
}

Vec4f TransferFunction::at(double s) const {
  if (points_.empty()) return Vec4f::Zero();
  if (!(s > points_.front().scalar)) return points_.front().rgba;
  if (!(s < points_.back().scalar)) return points_.back().rgba;
  size_t hi = 1;
  while (points_[hi].scalar <= s) ++hi;
  const Point& a = points_[hi - 1];
  const Point& b = points_[hi];
  const float t = float((s - a.scalar) / (b.scalar - a.scalar));
  return a.rgba + t * (b.rgba - a.rgba);
}

TransferFunction TransferFunction::resolve(double lo, double hi) const {
  TransferFunction out = *this;
  if (!relative_) return out;
  for (Point& p : out.points_) p.scalar = lo + p.scalar * (hi - lo);
  out.relative_ = false;
  return out;
}

const std::vector<std::string>& TransferFunction::presetNames() {
  static const std::vector<std::string> names{"grey", "bone", "tissue", "hot", "orbital"};
  return names;
}

TransferFunction TransferFunction::preset(const std::string& name) {
  using P = Point;
  std::vector<P> p;
  if (name == "grey") {
    p = {P{0.0, {0, 0, 0, 0}}, P{1.0, {1, 1, 1, 0.6f}}};
  } else if (name == "bone") {
    p = {P{0.0, {0, 0, 0, 0}}, P{0.45, {0.8f, 0.6f, 0.5f, 0}}, P{0.6, {0.95f, 0.9f, 0.8f, 0.5f}},
         P{1.0, {1, 1, 1, 0.9f}}};
  } else if (name == "tissue") {
    p = {P{0.0, {0, 0, 0, 0}}, P{0.2, {0.8f, 0.35f, 0.3f, 0}}, P{0.35, {0.9f, 0.5f, 0.4f, 0.05f}},
         P{0.6, {0.95f, 0.85f, 0.75f, 0.1f}}, P{0.8, {1, 1, 0.95f, 0.8f}}, P{1.0, {1, 1, 1, 0.9f}}};
  } else if (name == "hot") {
    p = {P{0.0, {0, 0, 0, 0}}, P{0.33, {0.8f, 0, 0, 0.05f}}, P{0.66, {1, 0.8f, 0, 0.3f}},
         P{1.0, {1, 1, 1, 0.8f}}};
  } else if (name == "orbital") {
    p = {P{0.0, {0, 0, 0, 0}}, P{0.1, {0.2f, 0.3f, 0.9f, 0}}, P{0.2, {0.2f, 0.4f, 1, 0.04f}},
         P{0.5, {0.9f, 0.8f, 0.3f, 0.08f}}, P{0.8, {1, 0.4f, 0.2f, 0.4f}}, P{1.0, {1, 1, 1, 0.8f}}};
  } else {
    std::string list;
    for (const auto& n : presetNames()) list += (list.empty() ? "" : ", ") + n;
    throw ParameterError("tf", "", "unknown transfer function preset '" + name + "', expected one of " + list);
  }
  return TransferFunction(std::move(p), true);
}

TransferFunction TransferFunction::loadOrPreset(const std::string& spec) {
  if (spec.rfind("preset:", 0) == 0) return preset(spec.substr(7));
  for (const auto& n : presetNames())
    if (spec == n) return preset(n);
  return load(spec);
}

}  // namespace kinvis

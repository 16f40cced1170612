#pragma once
// Piecewise-linear transfer functions over scalar values, in one text format shared by the
// rendering TF (scalar -> RGBA) and the particle TF (scalar -> [0, 1], Sec. IV-D, Fig. 9).
// The format (docs/volumes.md): '#' starts a comment; an optional first directive line
// "kinvis-tf 1"; an optional "relative" line (scalars are fractions of the volume's value range);
// then one control point per line, either "scalar weight" (2 columns) or "scalar r g b a"
// (5 columns), all rows with the same column count, scalars non-decreasing, colours in [0, 1].
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// A piecewise-linear map scalar -> RGBA, clamped to the first/last point outside its range.
class TransferFunction {
 public:
  /// One control point.
  struct Point {
    double scalar;  ///< absolute scalar value (or a fraction of the range when relative)
    Vec4f rgba;     ///< colour and opacity in [0, 1]
  };

  TransferFunction() = default;
  /// Builds from points (scalars non-decreasing); relative: scalars are fractions of the range.
  TransferFunction(std::vector<Point> points, bool relative = false);

  /// Parses the text format; errors are InputError(source, "line N", what).
  static TransferFunction parse(const std::string& text, const std::string& source);
  /// Reads and parses a file; a missing file is an InputError.
  static TransferFunction load(const std::string& path);
  /// Text of this TF in the file format (round-trips through parse).
  std::string toText() const;

  /// Colour and opacity at scalar s (absolute units; call resolve first when relative).
  Vec4f at(double s) const;
  /// Copy whose scalars are absolute, mapping relative fractions onto [lo, hi].
  TransferFunction resolve(double lo, double hi) const;

  /// Control points.
  const std::vector<Point>& points() const { return points_; }
  /// Whether scalars are fractions of the value range.
  bool relative() const { return relative_; }
  /// True when the TF was given as 2-column "scalar weight" rows (grey = opacity = weight).
  bool weightsOnly() const { return weightsOnly_; }

  /// Names of the built-in rendering presets: grey, bone, tissue, hot, orbital.
  static const std::vector<std::string>& presetNames();
  /// A preset by name (relative scalars); InputError for an unknown name.
  static TransferFunction preset(const std::string& name);
  /// A preset name ("preset:NAME" or a bare preset name) or a file path.
  static TransferFunction loadOrPreset(const std::string& spec);

 private:
  std::vector<Point> points_;
  bool relative_ = false;
  bool weightsOnly_ = false;
};

}  // namespace kinvis

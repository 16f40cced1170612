#pragma once
// The particle transfer function (PTF, Sec. IV-D, Fig. 9): a piecewise-linear map from scalar value
// to [0, 1] that says which level sets may hold particles and how densely. It is 0 outside its
// first and last control points. Each connected stretch where it is > 0 is a *band*; particles in
// different bands are on different sheets (two PTF peaks = two nested level sets, Fig. 9).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kinvis/volume/transfer_function.hpp"

namespace kinvis {

struct ScalarVolume;

/// Piecewise-linear scalar -> [0, 1] with exact integrals and inverse-CDF sampling.
class ParticleTransferFunction {
 public:
  ParticleTransferFunction() = default;
  /// From control points (scalar, weight); scalars non-decreasing, weights in [0, 1].
  ParticleTransferFunction(std::vector<double> scalars, std::vector<double> weights);
  /// From a (resolved, absolute) transfer function: its opacity is the weight.
  static ParticleTransferFunction fromTransferFunction(const TransferFunction& tf);
  /// Narrow triangles of height 1 and half-width `halfWidth` around each isovalue (`--iso V`).
  static ParticleTransferFunction narrow(std::vector<double> isovalues, double halfWidth);
  /// Weight 1 on every scalar in [lo, hi] (lo < hi): particles on all level sets, spread in
  /// proportion to their area (Sec. V-B: volume particle textures are simulated for all values).
  static ParticleTransferFunction everywhere(double lo, double hi);
  /// everywhere() over the volume's value range.
  static ParticleTransferFunction everywhere(const ScalarVolume& volume);

  /// Weight at scalar s.
  double at(double s) const;
  /// Integral of the weight over [a, b] (a <= b), scalar units.
  double integral(double a, double b) const;
  /// The scalar s in [a, b] whose share of integral(a, b) below it is u in [0, 1]; (a+b)/2
  /// when the integral is 0.
  double sampleIn(double a, double b, double u) const;

  /// Connected stretches [lo, hi] where the weight is > 0, in increasing order.
  const std::vector<std::pair<double, double>>& bands() const { return bands_; }
  /// Index of the band containing s, or -1.
  int bandOf(double s) const;
  /// Lowest and highest scalar with a non-zero weight (lo > hi when the PTF is all zero).
  std::pair<double, double> support() const;
  /// True when no weight is > 0.
  bool empty() const { return bands_.empty(); }
  /// Control points.
  const std::vector<double>& scalars() const { return x_; }
  /// Weights at the control points.
  const std::vector<double>& weights() const { return w_; }
  /// The control points in the TF text format ("scalar weight" rows, absolute scalars, full
  /// double precision), for `--ptf FILE`.
  std::string toText() const;

 private:
  void findBands();
  std::vector<double> x_, w_;
  std::vector<std::pair<double, double>> bands_;
};

/// The PTF the shared options ask for: `--iso V[,V2...]` (narrow peaks of half-width 1e-4 of the
/// value range), else `--ptf FILE` (relative scalars resolved on the volume's range), else a narrow
/// peak at volume.defaultIso(). Throws InputError for an all-zero PTF or isovalues outside the range.
ParticleTransferFunction makeParticleTf(const ScalarVolume& volume, const std::vector<double>& isos,
                                        const std::string& ptfPath);

}  // namespace kinvis

// write_scan N OUT.mhd [--seed S]: writes a synthetic CT-like head of N^3 samples as MetaImage
// (OUT.mhd and OUT.raw, unsigned 16-bit, 0.5 mm voxels), slice by slice so that even 1024^3 takes
// only a slice of memory. For the measurements of docs/PERFORMANCE.md "Fields by brick" (issue 19):
// air 0, soft tissue about 1040, a skull about 3 % of the width thick at about 2200, brain 1030
// with two ventricles at 1005, and Gaussian noise of 20. The bone's level set is `--iso 1600`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

/// Signed distance-like value of an ellipsoid: < 0 inside, 0 on it.
double ellipsoid(double x, double y, double z, double a, double b, double c) {
  return std::sqrt((x / a) * (x / a) + (y / b) * (y / b) + (z / c) * (z / c)) - 1.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 5 && std::strcmp(argv[3], "--seed") == 0)) {
    std::fprintf(stderr, "usage: write_scan N OUT.mhd [--seed S]\n");
    return 2;
  }
  const int n = std::atoi(argv[1]);
  if (n < 8 || n > 4096) {
    std::fprintf(stderr, "write_scan: N must be 8 to 4096, got '%s'\n", argv[1]);
    return 2;
  }
  const std::string mhd = argv[2];
  if (mhd.size() < 5 || mhd.substr(mhd.size() - 4) != ".mhd") {
    std::fprintf(stderr, "write_scan: OUT must end in .mhd\n");
    return 2;
  }
  const std::string raw = mhd.substr(0, mhd.size() - 4) + ".raw";
  const std::string rawName = raw.substr(raw.find_last_of('/') + 1);
  std::mt19937_64 rng(argc == 5 ? std::strtoull(argv[4], nullptr, 10) : 1);
  std::normal_distribution<float> noise(0.0f, 20.0f);
  std::ofstream out(raw, std::ios::binary);
  std::vector<uint16_t> slice(size_t(n) * n);
  const double half = 0.5 * (n - 1);
  const double skull = 0.03 * 2;  // thickness in units of the half-width
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = (i - half) / half, y = (j - half) / half, z = (k - half) / half;
        const double skin = ellipsoid(x, y, z, 0.78, 0.9, 0.85);
        const double bone = ellipsoid(x, y, z, 0.72, 0.84, 0.79);
        const double ventricleL = ellipsoid(x - 0.12, y + 0.05, z - 0.1, 0.07, 0.22, 0.1);
        const double ventricleR = ellipsoid(x + 0.12, y + 0.05, z - 0.1, 0.07, 0.22, 0.1);
        double v = 0;
        if (skin < 0) v = 1040;
        if (bone < 0 && bone > -skull) v = 2200;
        if (bone <= -skull) v = std::min(ventricleL, ventricleR) < 0 ? 1005 : 1030;
        v += noise(rng);
        slice[size_t(j) * n + i] = uint16_t(std::clamp(v, 0.0, 65535.0));
      }
    out.write(reinterpret_cast<const char*>(slice.data()), std::streamsize(slice.size() * sizeof(uint16_t)));
  }
  if (!out) {
    std::fprintf(stderr, "write_scan: could not write %s\n", raw.c_str());
    return 1;
  }
  std::ofstream header(mhd);
  header << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
         << "DimSize = " << n << " " << n << " " << n << "\nElementSpacing = 0.5 0.5 0.5\n"
         << "ElementType = MET_USHORT\nElementDataFile = " << rawName << "\n";
  return header ? 0 : 1;
}

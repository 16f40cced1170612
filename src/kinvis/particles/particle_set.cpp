#include "kinvis/particles/particle_set.hpp"

#include "kinvis/core/parallel.hpp"

namespace kinvis {

namespace {
template <class T>
void permuteArray(std::vector<T>& a, const std::vector<uint32_t>& order, std::vector<T>& tmp) {
  const size_t n = order.size();
  tmp.resize(a.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t k = 0; k < n; ++k) tmp[k] = a[order[k]];
  a.swap(tmp);
}
}  // namespace

void ParticleSet::resize(size_t n) {
  for (auto* a : {&px, &py, &pz, &dx, &dy, &dz, &u, &v, &iso, &age, &lifetime}) a->resize(n, 0.f);
  face.resize(n, -1);
  id.resize(n, 0);
}

void ParticleSet::permute(const std::vector<uint32_t>& order) {
  std::vector<float> tf;
  for (auto* a : {&px, &py, &pz, &dx, &dy, &dz, &u, &v, &iso, &age, &lifetime})
    permuteArray(*a, order, tf);
  std::vector<int32_t> ti;
  permuteArray(face, order, ti);
  std::vector<uint32_t> tu;
  permuteArray(id, order, tu);
}

void LocalFrames::resize(size_t n) {
  for (auto* a : {&nx, &ny, &nz, &cx, &cy, &cz, &anisotropy, &k1, &k2, &gradientMagnitude})
    a->resize(n, 0.f);
  for (auto* a : {&gx, &gy, &gz, &guide}) a->resize(wantGuide ? n : 0, 0.f);
}

}  // namespace kinvis

// OFF checks before assimp: its OFF reader accepts out-of-range face indices and short files
// silently, so counts and indices are checked here.
#include <string_view>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/preflight.hpp"
#include "kinvis/io/mesh/text_scanner.hpp"

namespace kinvis::meshio {

void checkOff(const std::string& path, const std::string& bytes) {
  TextScanner scan(bytes, 0, 1);
  std::string_view token;
  auto fail = [&](const std::string& what) {
    return InputError(path, "line " + std::to_string(scan.line()), what);
  };
  if (!scan.next(token) || token.size() < 3 || token.substr(token.size() - 3) != "OFF")
    throw fail("not an OFF file; expected it to start with OFF");
  const int dims = token.find('4') != std::string_view::npos ? 4 : 3;
  int64_t counts[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    if (!scan.next(token)) throw fail("truncated: expected vertex, face and edge counts");
    if (k == 0 && token == "BINARY") throw fail("binary OFF is not supported; expected ASCII OFF");
    if (!TextScanner::toInt(token, counts[k]) || counts[k] < 0)
      throw fail("count '" + std::string(token) + "' is not a non-negative integer");
  }
  const int64_t nv = counts[0], nf = counts[1];
  for (int64_t v = 0; v < nv; ++v) {
    for (int k = 0; k < dims; ++k)
      if (!scan.next(token, k > 0))
        throw fail(k == 0 ? "truncated: expected " + std::to_string(nv) + " vertices, found " +
                                std::to_string(v)
                          : "vertex " + std::to_string(v) + " has fewer than " +
                                std::to_string(dims) + " coordinates");
    scan.skipLine();  // optional colour or normal
  }
  for (int64_t f = 0; f < nf; ++f) {
    int64_t n = 0;
    if (!scan.next(token))
      throw fail("truncated: expected " + std::to_string(nf) + " faces, found " + std::to_string(f));
    if (!TextScanner::toInt(token, n) || n < 0)
      throw fail("face " + std::to_string(f) + ": corner count '" + std::string(token) +
                 "' is not a non-negative integer");
    for (int64_t k = 0; k < n; ++k) {
      int64_t i = 0;
      if (!scan.next(token, true))
        throw fail("face " + std::to_string(f) + " has fewer than " + std::to_string(n) + " indices");
      if (!TextScanner::toInt(token, i) || i < 0 || i >= nv)
        throw fail("face " + std::to_string(f) + ": vertex index '" + std::string(token) +
                   "' out of range; expected 0.." + std::to_string(nv - 1));
    }
    scan.skipLine();  // optional colour
  }
}

}  // namespace kinvis::meshio

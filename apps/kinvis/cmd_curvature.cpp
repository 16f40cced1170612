// kinvis curvature MESH -o FILE [--metrics FILE.json]: per-vertex principal curvatures and first
// principal direction, one line per vertex of the file in the file's vertex order: `k1 k2 d1x d1y
// d1z` (world frame, 1/world units, |k1| >= |k2|, positive = convex for outward normals); a vertex
// no triangle uses gets `nan nan nan nan nan`. See docs/curvature.md, docs/input-formats.md.
#include <charconv>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/mesh/curvature.hpp"

namespace kinvis::app {

namespace {

struct CurvatureCli {
  std::string mesh, out, metrics, method = "height";
  int rings = CurvatureOptions{}.rings;
  int degree = CurvatureOptions{}.degree;
  int threads = 0;
};

/// Appends v in the shortest form that reads back to the same double.
void appendNumber(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

/// The text output: one `k1 k2 d1x d1y d1z` line per entry of order (mesh vertex, -1 = none).
std::string formatCurvature(const VertexCurvature& c, const std::vector<int32_t>& order) {
  std::string s;
  s.reserve(order.size() * 80);
  for (int32_t v : order) {
    if (v < 0) {
      s += "nan nan nan nan nan\n";
      continue;
    }
    appendNumber(s, c.k1[v]);
    for (double x : {c.k2[v], c.d1[v].x(), c.d1[v].y(), c.d1[v].z()}) {
      s += ' ';
      appendNumber(s, x);
    }
    s += '\n';
  }
  return s;
}

void writeText(AtomicFile& file, const std::string& contents) {
  {
    std::ofstream out(file.tempPath(), std::ios::binary);
    out << contents;
    out.close();
    if (!out) throw InputError(file.path(), "", "cannot write (disk full or no permission?)");
  }
  file.commit();
}

void runCurvature(const CurvatureCli& cli) {
  setThreadCount(cli.threads);
  CurvatureOptions options;
  if (cli.method == "height")
    options.method = CurvatureMethod::HeightFit;
  else if (cli.method == "face")
    options.method = CurvatureMethod::FaceTensor;
  else
    throw InputError("--method", "", "expected 'height' or 'face', got '" + cli.method + "'");
  options.rings = cli.rings;
  options.degree = cli.degree;
  // Check the output locations before the work, so a bad path fails at once.
  AtomicFile out(cli.out);
  std::unique_ptr<AtomicFile> metrics;
  if (!cli.metrics.empty()) metrics = std::make_unique<AtomicFile>(cli.metrics);

  const TriMesh mesh = loadMesh(cli.mesh);
  Stopwatch watch;
  const VertexCurvature curvature = computeCurvature(mesh, options);
  const double seconds = watch.seconds();
  log::info("curvature of " + std::to_string(mesh.vertexCount()) + " vertices in " +
            std::to_string(seconds) + " s");
  writeText(out, formatCurvature(curvature, mesh.fileOrder()));
  if (metrics) {
    const nlohmann::json j = {{"curvature_seconds", seconds},
                              {"vertices", mesh.vertexCount()},
                              {"file_vertices", mesh.fileVertexCount()},
                              {"faces", mesh.faceCount()},
                              {"method", cli.method},
                              {"rings", options.rings},
                              {"degree", options.degree},
                              {"threads", threadCount()}};
    writeText(*metrics, j.dump(2) + "\n");
  }
}

}  // namespace

void addCurvatureCommand(CLI::App& app) {
  auto cli = std::make_shared<CurvatureCli>();
  CLI::App* cmd = app.add_subcommand(
      "curvature", "per-vertex principal curvatures and directions of a mesh, as text");
  cmd->add_option("MESH", cli->mesh, "mesh file or builtin:NAME[?key=value&...]")->required();
  cmd->add_option("-o,--out", cli->out, "output: one `k1 k2 d1x d1y d1z` line per vertex, in the file's order")
      ->required();
  cmd->add_option("--metrics", cli->metrics, "write curvature_seconds, vertices, faces (JSON)");
  cmd->add_option("--method", cli->method, "height (k-ring height fit) or face (Rusinkiewicz 2004)")
      ->capture_default_str();
  cmd->add_option("--rings", cli->rings, "height fit: neighbourhood rings (1 or 2)")
      ->capture_default_str();
  cmd->add_option("--degree", cli->degree, "height fit: polynomial degree (2 or 3)")
      ->capture_default_str();
  cmd->add_option("--threads", cli->threads, "worker threads (0 = all cores)");
  cmd->callback([cli] { runCurvature(*cli); });
}

}  // namespace kinvis::app

// kinvis info INPUT [--json]: what kinvis sees before it runs (issue 14). The numbers come from
// the library (describeMesh, describeVolume); this file only formats them, as text or JSON.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/mesh/mesh_info.hpp"
#include "kinvis/volume/volume_fields.hpp"
#include "kinvis/volume/volume_info.hpp"
#include "sim_options.hpp"

namespace kinvis::app {

namespace {

struct InfoCli {
  std::string input, maxMemory = "3G";
  RawVolumeText raw;
  bool json = false;
  int threads = 0;
};

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

template <class V>
std::string triple(const V& v) {
  return num(v[0]) + " " + num(v[1]) + " " + num(v[2]);
}

template <class V>
nlohmann::json array3(const V& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

std::string mib(size_t bytes) { return num(double(bytes) / double(1 << 20)) + " MiB"; }

nlohmann::json spreadJson(const ValueSpread& s) {
  return {{"min", s.min}, {"p5", s.p5}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

std::string spreadText(const ValueSpread& s) {
  return "min " + num(s.min) + ", p5 " + num(s.p5) + ", median " + num(s.median) + ", p95 " + num(s.p95) +
         ", max " + num(s.max);
}

void printMesh(const InfoCli& cli) {
  CleanReport report;
  const TriMesh mesh = loadMesh(cli.input, &report);
  const MeshInfo m = describeMesh(mesh, report.droppedDegenerate);
  if (cli.json) {
    const nlohmann::json j = {
        {"input", cli.input}, {"kind", "mesh"}, {"vertices", m.vertices}, {"file_vertices", m.fileVertices},
        {"unused_file_vertices", m.unusedFileVertices}, {"faces", m.faces}, {"components", m.components},
        {"boundary_edges", m.boundaryEdges}, {"non_manifold_edges", m.nonManifoldEdges},
        {"degenerate_faces_dropped", m.degenerateDropped},
        {"bounds", {{"min", array3(m.bounds.lo)}, {"max", array3(m.bounds.hi)}}}, {"area", m.area},
        {"curvature", {{"k1", spreadJson(m.k1)}, {"k2", spreadJson(m.k2)}}}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "input: " << cli.input << "\nkind: mesh\n"
            << "vertices: " << m.vertices << "\n"
            << "file vertices: " << m.fileVertices << " (" << m.unusedFileVertices << " used by no face)\n"
            << "faces: " << m.faces << "\n"
            << "components: " << m.components << "\n"
            << "boundary edges: " << m.boundaryEdges << "\n"
            << "non-manifold edges: " << m.nonManifoldEdges << "\n"
            << "degenerate faces dropped: " << m.degenerateDropped << "\n"
            << "bounding box: " << triple(m.bounds.lo) << " .. " << triple(m.bounds.hi) << " (size "
            << triple(Vec3f(m.bounds.hi - m.bounds.lo)) << ")\n"
            << "area: " << num(m.area) << "\n"
            << "k1: " << spreadText(m.k1) << "\n"
            << "k2: " << spreadText(m.k2) << "\n";
}

/// One text row per histogram bin: its range, count and a bar; the chosen isovalue is marked.
std::string histogramText(const ValueHistogram& h, double iso) {
  uint64_t most = 1;
  for (uint64_t c : h.counts) most = std::max(most, c);
  std::string s;
  for (size_t b = 0; b < h.counts.size(); ++b) {
    const double lo = h.binLow(b), hi = h.binLow(b + 1);
    const int bar = h.counts[b] == 0 ? 0 : std::max(1, int(40.0 * double(h.counts[b]) / double(most) + 0.5));
    char row[96];
    std::snprintf(row, sizeof row, "  %12s .. %-12s %10llu ", num(lo).c_str(), num(hi).c_str(),
                  static_cast<unsigned long long>(h.counts[b]));
    s += row + std::string(size_t(bar), '#');
    if (iso >= lo && (iso < hi || b + 1 == h.counts.size())) s += "  <- iso";
    s += "\n";
  }
  return s;
}

void printVolume(const InfoCli& cli) {
  const ScalarVolume volume = loadVolume(cli.input, parseRawVolumeOptions(cli.raw));
  const VolumeInfo v = describeVolume(volume);
  const size_t budget = parseByteSize(cli.maxMemory);
  // What the particles on the chosen level set need: the bricks it may cross (docs/volumes.md
  // "Fields by brick").
  const std::string fits = v.isoBytes <= budget                 ? "with the Hessian"
                           : v.isoBytesWithoutHessian <= budget ? "without the Hessian (differenced from the gradient)"
                                                                : "no";
  // Only files that say so have an anatomical frame (NIfTI qform/sform, NRRD space, DICOM); the
  // default view follows it (docs/rendering.md "Views").
  const bool oriented = volume.oriented;
  const std::string type = volume.storedType.empty() ? "unknown" : volume.storedType;
  if (cli.json) {
    nlohmann::json direction = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) direction.push_back(array3(v.direction.row(r)));
    const nlohmann::json j = {
        {"input", cli.input}, {"kind", "volume"}, {"dims", array3(v.dims)}, {"stored_type", type},
        {"spacing", array3(v.spacing)}, {"origin", array3(v.origin)}, {"direction", direction},
        {"orientation", oriented ? nlohmann::json(v.orientation) : nlohmann::json(nullptr)},
        {"bounds", {{"min", array3(v.bounds.lo)}, {"max", array3(v.bounds.hi)}}},
        {"value_range", {v.minValue, v.maxValue}},
        {"histogram", {{"lo", v.histogram.lo}, {"hi", v.histogram.hi}, {"counts", v.histogram.counts}}},
        {"iso", {{"value", v.iso.value}, {"reason", v.iso.reason}, {"from_data", v.iso.fromData}}},
        {"memory",
         {{"fields_bytes", v.fieldBytes}, {"fields_bytes_without_hessian", v.fieldBytesWithoutHessian},
          {"bricks", v.bricks}, {"iso_bricks", v.isoBricks}, {"iso_fields_bytes", v.isoBytes},
          {"iso_fields_bytes_without_hessian", v.isoBytesWithoutHessian}, {"max_memory_bytes", budget},
          {"fits", fits}}}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "input: " << cli.input << "\nkind: volume\n"
            << "dims: " << v.dims.x() << " " << v.dims.y() << " " << v.dims.z() << " (" << volume.voxelCount()
            << " samples)\n"
            << "stored type: " << type << " (kinvis holds float32)\n"
            << "spacing: " << triple(v.spacing) << "\n"
            << "origin: " << triple(v.origin) << "\n"
            << "direction: " << triple(v.direction.row(0)) << " / " << triple(v.direction.row(1)) << " / "
            << triple(v.direction.row(2)) << " (rows; columns are the i, j, k axes)\n"
            << "orientation: "
            << (oriented ? v.orientation + " (from the file; axis code in ITK's LPS world)"
                         : std::string("none in the file (the index axes; first seen with +Z up)"))
            << "\n"
            << "bounding box: " << triple(v.bounds.lo) << " .. " << triple(v.bounds.hi) << "\n"
            << "value range: " << num(v.minValue) << " .. " << num(v.maxValue) << "\n"
            << "histogram:\n"
            << histogramText(v.histogram, v.iso.value)
            << "iso: " << formatIsovalue(v.iso.value) << " (" << v.iso.reason << ")\n"
            << "field memory: " << mib(v.isoBytes) << " with the Hessian, " << mib(v.isoBytesWithoutHessian)
            << " without, at the iso (" << v.isoBricks << " of " << v.bricks << " bricks; the whole grid "
            << mib(v.fieldBytes) << "); --max-memory " << mib(budget) << "; fits: " << fits << "\n";
}

void runInfo(const InfoCli& cli) {
  setThreadCount(cli.threads);
  if (isVolumeInput(cli.input, parseRawVolumeOptions(cli.raw)))
    printVolume(cli);
  else
    printMesh(cli);
}

}  // namespace

void addInfoCommand(CLI::App& app) {
  auto cli = std::make_shared<InfoCli>();
  CLI::App* cmd = app.add_subcommand("info", "what kinvis sees in an input: counts, topology, range, histogram, isovalue");
  cmd->add_option("input", cli->input, "mesh file, volume file, or builtin:NAME[?key=value&...]")->required();
  cmd->add_flag("--json", cli->json, "print the same numbers as JSON");
  cmd->add_option("--max-memory", cli->maxMemory, "volume: budget for derived fields to check against (default 3G)");
  cmd->add_option("--dims", cli->raw.dims, "raw volume: samples X,Y,Z");
  cmd->add_option("--type", cli->raw.type, "raw volume: u8 i8 u16 i16 u32 i32 f32 f64");
  cmd->add_option("--spacing", cli->raw.spacing, "raw volume: voxel size SX,SY,SZ (default 1,1,1)");
  cmd->add_option("--header-bytes", cli->raw.headerBytes, "raw volume: bytes to skip before the samples");
  cmd->add_option("--endian", cli->raw.endian, "raw volume: little|big (default little)")
      ->check(CLI::IsMember({"little", "big"}));
  cmd->add_option("--threads", cli->threads, "worker threads for the curvature (0 = all cores)");
  cmd->callback([cli] { runInfo(*cli); });
}

}  // namespace kinvis::app

// `kinvis info INPUT [--json]` (issue 14): numbers that are known for the inputs (a closed torus,
// an open cube, a raw volume of known dims, spacing and range), the JSON the same as the text, and
// the one-line errors of every command. Also the stderr line of the isovalue chosen from the data.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using ::kinvis::test::kinvis;
using Result = ::kinvis::test::RunResult;

/// The value after "key: " on its own line of text (the info format), or "" when missing.
std::string field(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

long intField(const std::string& text, const std::string& key) { return std::stol(field(text, key)); }

/// `kinvis info ARGS --json`, stdout only (warnings such as dropped triangles go to stderr).
nlohmann::json infoJson(const std::string& args) {
  const Result r = ::kinvis::test::run(std::string("('") + KINVIS_EXE + "' info " + args + " --json 2>/dev/null)");
  EXPECT_EQ(r.code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

/// A cube with its top face (two triangles) missing, one degenerate triangle and one unused vertex.
std::string openCubeObj() {
  return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nv 9 9 9\n"
         "f 1 3 2\nf 1 4 3\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n"
         "f 1 2 2\n";
}

/// 4 x 5 x 6 u8 raw volume with value i + j + k (range 0..12).
fs::path rampRaw(const fs::path& dir) {
  const fs::path path = dir / "ramp.raw";
  std::ofstream out(path, std::ios::binary);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 4; ++i) out.put(char(uint8_t(i + j + k)));
  return path;
}

/// n^3 u8 label map: 1 inside a ball of radius n/3, else 0.
fs::path labelRaw(const fs::path& dir, int n) {
  const fs::path path = dir / "label.raw";
  std::ofstream out(path, std::ios::binary);
  const double c = 0.5 * (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        out.put(char((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c) < n * n / 9.0 ? 1 : 0));
  return path;
}

TEST(InfoCli, TorusIsOneClosedComponent) {
  const Result r = kinvis("info builtin:torus");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(field(r.output, "kind"), "mesh");
  EXPECT_EQ(intField(r.output, "components"), 1);
  EXPECT_EQ(intField(r.output, "boundary edges"), 0);
  EXPECT_EQ(intField(r.output, "non-manifold edges"), 0);
  EXPECT_EQ(intField(r.output, "faces"), 2 * intField(r.output, "vertices"));  // genus 1: F = 2V
  const nlohmann::json j = infoJson("builtin:torus");
  EXPECT_EQ(j["vertices"].get<long>(), intField(r.output, "vertices"));
  EXPECT_EQ(j["faces"].get<long>(), intField(r.output, "faces"));
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_edges"], 0);
  // R = 1, r = 0.4: k1 = 1/r = 2.5 everywhere on the tube (the larger magnitude), k2 from
  // -1/(R - r)... 1/(R + r) ~ 0.714 outside.
  EXPECT_NEAR(j["curvature"]["k1"]["median"].get<double>(), 2.5, 0.05);
  EXPECT_NEAR(j["curvature"]["k2"]["max"].get<double>(), 1 / 1.4, 0.05);
  EXPECT_NEAR(j["bounds"]["max"][0].get<double>(), 1.4, 1e-3);
  EXPECT_GT(j["bounds"]["max"][2].get<double>(), 0.39);
  EXPECT_LT(j["bounds"]["max"][2].get<double>(), 0.4 + 1e-4);
}

TEST(InfoCli, OpenMeshCountsItsBoundaryAndWhatWasDropped) {
  const fs::path dir = ::kinvis::test::freshDir("info_open");
  const fs::path obj = dir / "open_cube.obj";
  std::ofstream(obj) << openCubeObj();
  const Result r = kinvis(std::string("info '") + obj.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(intField(r.output, "boundary edges"), 4);  // the rim of the missing top face
  EXPECT_EQ(intField(r.output, "faces"), 10);
  EXPECT_EQ(intField(r.output, "vertices"), 8);
  EXPECT_EQ(intField(r.output, "degenerate faces dropped"), 1);
  EXPECT_EQ(field(r.output, "file vertices"), "9 (1 used by no face)");
  const nlohmann::json j = infoJson(std::string("'") + obj.string() + "'");
  EXPECT_EQ(j["boundary_edges"], 4);
  EXPECT_EQ(j["degenerate_faces_dropped"], 1);
  EXPECT_EQ(j["unused_file_vertices"], 1);
  // A plane of n x n cells: 4n boundary edges; two sheets: two components.
  EXPECT_EQ(infoJson("'builtin:plane?n=6'")["boundary_edges"], 24);
  EXPECT_EQ(infoJson("'builtin:sheets?n=4'")["components"], 2);
}

TEST(InfoCli, RawVolumeDimsSpacingRangeAndHistogram) {
  const fs::path dir = ::kinvis::test::freshDir("info_raw");
  const std::string raw = std::string("'") + rampRaw(dir).string() + "' --dims 4,5,6 --type u8 --spacing 1,2,3";
  const Result r = kinvis("info " + raw);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(field(r.output, "kind"), "volume");
  EXPECT_EQ(field(r.output, "dims"), "4 5 6 (120 samples)");
  EXPECT_EQ(field(r.output, "spacing"), "1 2 3");
  EXPECT_EQ(field(r.output, "value range"), "0 .. 12");
  EXPECT_EQ(field(r.output, "stored type"), "uint8 (kinvis holds float32)");
  EXPECT_NE(r.output.find("<- iso"), std::string::npos) << r.output;
  const nlohmann::json j = infoJson(raw);
  EXPECT_EQ(j["dims"], nlohmann::json::array({4, 5, 6}));
  EXPECT_EQ(j["spacing"], nlohmann::json::array({1.0, 2.0, 3.0}));
  EXPECT_EQ(j["value_range"], nlohmann::json::array({0.0, 12.0}));
  EXPECT_EQ(j["stored_type"], "uint8");
  EXPECT_EQ(j["bounds"]["max"], nlohmann::json::array({3.0, 8.0, 15.0}));
  uint64_t total = 0;
  for (const auto& c : j["histogram"]["counts"]) total += c.get<uint64_t>();
  EXPECT_EQ(total, 120u);
  EXPECT_EQ(j["histogram"]["counts"].size(), 20u);
  EXPECT_TRUE(j["iso"]["from_data"].get<bool>());
  const double iso = j["iso"]["value"];
  EXPECT_GT(iso, 0.0);
  EXPECT_LT(iso, 12.0);
  EXPECT_NEAR(std::stod(field(r.output, "iso")), iso, 1e-5 * iso) << r.output;
  // 120 voxels x 40 bytes with the Hessian fit any budget; 1 byte fits nothing.
  EXPECT_GE(j["memory"]["fields_bytes"].get<uint64_t>(), 120u * 40);
  EXPECT_EQ(j["memory"]["fits"], "with the Hessian");
  EXPECT_EQ(infoJson(raw + " --max-memory 1")["memory"]["fits"], "no");
}

TEST(InfoCli, BuiltinVolumeReportsItsSuggestedIso) {
  const nlohmann::json j = infoJson("'builtin:sphere-field?n=16'");
  EXPECT_EQ(j["kind"], "volume");
  EXPECT_EQ(j["dims"], nlohmann::json::array({16, 16, 16}));
  EXPECT_FALSE(j["iso"]["from_data"].get<bool>());
  EXPECT_TRUE(j["orientation"].is_null());
}

TEST(InfoCli, OrientationOnlyWhereTheFileGivesOne) {
  // Two NRRDs with the same samples, one with an anatomical space (RAS: ITK turns it into LPS).
  const fs::path dir = ::kinvis::test::freshDir("info_oriented");
  for (const bool space : {false, true}) {
    const fs::path path = dir / (space ? "ras.nrrd" : "plain.nrrd");
    std::ofstream out(path, std::ios::binary);
    out << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n";
    if (space) out << "space: right-anterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,2)\n";
    else out << "spacings: 1 1 2\n";
    out << "\n" << std::string(64, char(7));
    out.close();
    const nlohmann::json j = infoJson(std::string("'") + path.string() + "'");
    if (space) {
      EXPECT_EQ(j["orientation"], "RAS");
    } else {
      EXPECT_TRUE(j["orientation"].is_null());
    }
  }
}

TEST(InfoCli, BadInputIsOneLineAndExitTwo) {
  for (const std::string input : {"/nonexistent/mesh.obj", "/nonexistent/head.nrrd", "builtin:torus?RR=2"}) {
    const Result r = kinvis("info '" + input + "'");
    EXPECT_EQ(r.code, 2) << input << "\n" << r.output;
    ASSERT_FALSE(r.output.empty());
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line expected:\n" << r.output;
  }
  const fs::path dir = ::kinvis::test::freshDir("info_bad_raw");
  const Result r = kinvis(std::string("info '") + rampRaw(dir).string() + "' --dims 4,5,7 --type u8");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
}

TEST(InfoCli, VolumeWithoutIsoSaysOnStderrWhichIsoWasChosen) {
  const fs::path dir = ::kinvis::test::freshDir("info_iso_line");
  const std::string raw = std::string("'") + labelRaw(dir, 20).string() + "' --dims 20,20,20 --type u8";
  const Result r = kinvis("simulate " + raw + " --particles 50 --steps 2 --metrics '" + (dir / "m.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("kinvis: iso 0.5 chosen from the histogram (Otsu); --iso to change"), std::string::npos)
      << r.output;
  const Result given = kinvis("simulate " + raw + " --iso 0.3 --particles 50 --steps 2 --metrics '" +
                              (dir / "m2.json").string() + "'");
  ASSERT_EQ(given.code, 0) << given.output;
  EXPECT_EQ(given.output.find("chosen from the histogram"), std::string::npos) << given.output;
  const Result builtin = kinvis(std::string("simulate 'builtin:sphere-field?n=24' --particles 50 --steps 2 --metrics '") +
                                (dir / "m3.json").string() + "'");
  ASSERT_EQ(builtin.code, 0) << builtin.output;
  EXPECT_EQ(builtin.output.find("chosen from the histogram"), std::string::npos) << builtin.output;
}

}  // namespace

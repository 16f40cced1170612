// Bad mesh files: each must give one InputError that names the file and the problem, never a
// crash (assimp itself crashes on a truncated binary PLY, so the reader checks lengths first).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>

#include "io/mesh_files.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/io/load_mesh.hpp"

namespace kinvis {
namespace {

using namespace testfiles;

// Loads path and expects an InputError whose message names the file and contains `what`.
void expectInputError(const std::string& path, const std::string& what) {
  try {
    loadMeshFile(path);
    ADD_FAILURE() << path << ": expected InputError containing '" << what << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg << "\nexpected: " << what;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

TEST(MeshErrors, MissingFile) { expectInputError((tmpDir() / "no_such_file.obj").string(), "not found"); }

TEST(MeshErrors, DirectoryIsNotAFile) {
  std::filesystem::create_directories(tmpDir() / "dir.obj");
  expectInputError((tmpDir() / "dir.obj").string(), "not a regular file");
}

TEST(MeshErrors, EmptyFileInEveryFormat) {
  for (const char* ext : {"obj", "ply", "off", "stl", "gltf", "glb"})
    expectInputError(writeFile(std::string("empty.") + ext, ""), "empty");
}

TEST(MeshErrors, UnknownExtension) {
  expectInputError(writeFile("cube.xyz", cubeObj()), "unknown mesh file extension '.xyz'");
  expectInputError(writeFile("cube_noext", cubeObj()), "unknown mesh file extension");
}

TEST(MeshErrors, TruncatedBinaryPlyAtEveryLength) {
  for (bool big : {false, true}) {
    const std::string full = cubePlyBinary(big);
    const size_t body = plyHeader("binary_little_endian").size() + (big ? 3 : 0);
    // Cuts from the end of the header to one byte short of the full file (every vertex byte,
    // then every 3rd so each face's count and index bytes are cut somewhere).
    for (size_t cut = body; cut < full.size(); cut += cut < body + 96 ? 1 : 3)
      expectInputError(writeFile("trunc.ply", full.substr(0, cut)), "truncated binary PLY");
    expectInputError(writeFile("trunc.ply", full.substr(0, full.size() - 1)),
                     "truncated binary PLY: element 'face' row 12 of 12");
  }
}

TEST(MeshErrors, BinaryPlyDeclaringHugeCounts) {
  std::string s = plyHeader("binary_little_endian", 8, 2000000000);
  for (auto& v : kCubeVertices)
    for (float c : v) put(s, c);
  expectInputError(writeFile("huge.ply", s), "truncated binary PLY: element 'face'");
}

TEST(MeshErrors, PlyWithoutEndHeader) {
  expectInputError(writeFile("nohead.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"),
                   "end_header");
}

TEST(MeshErrors, PlyEndHeaderMustBeALine) {
  // "end_header" only inside another word: assimp would loop forever on this.
  std::string s = cubePlyAscii();
  s.replace(s.find("vertex_indices\nend_header"), 25, "vertex_end_header");
  expectInputError(writeFile("noend.ply", s), "header line 10: unknown PLY header keyword '0.000000'");
}

TEST(MeshErrors, PlyRowSplitOverTwoLines) {
  // Same token count, but assimp reads rows by line (and aborts on this one).
  std::string s = cubePlyAscii();
  s.replace(s.find("1.000000 0.000000 0.000000\n"), 9, "1.000\n000 ");
  expectInputError(writeFile("split.ply", s), "ASCII PLY element 'vertex' row 2 of 8: too few values");
  std::string extra = cubePlyAscii();
  extra.replace(extra.find("3 0 2 1\n"), 8, "3 0 2 1 7\n");
  expectInputError(writeFile("extra.ply", extra), "unexpected value '7'");
}

TEST(MeshErrors, PlyRowsAreTheLinesAssimpReads) {
  // assimp ends a line at '\n', '\r' or '\f', and skips what follows a line end up to the next
  // '\n': one empty line vanishes, a second one is a row. Each variant loads as the cube, or is
  // refused, as the release program's assimp read it (a blank row aborted it, fuzz_mesh_ply).
  const std::string cube = cubePlyAscii();
  const std::string second = "1.000000 0.000000 0.000000\n";
  auto variant = [&](const std::string& end) {
    std::string s = cube;
    return s.replace(s.find(second), second.size(), second.substr(0, second.size() - 1) + end);
  };
  for (const char* end : {"\r\n", "\r", "\f", "\r\r\n", " \t\n", "\n\n", "\n\r\n"}) {
    const TriMesh mesh = loadMeshFile(writeFile("ends.ply", variant(end)));
    EXPECT_EQ(mesh.vertexCount(), 8) << ::testing::PrintToString(end);
    EXPECT_EQ(mesh.faceCount(), 12) << ::testing::PrintToString(end);
  }
  for (const char* end : {"\n\n\n", "\r\n\r\n", "\n\t\n", "\n \n"})
    expectInputError(writeFile("blank.ply", variant(end)),
                     "ASCII PLY element 'vertex' row 3 of 8: a blank line where the row should be");
  // A carriage return inside a row ends it there, for assimp as for the check.
  std::string split = cube;
  split.replace(split.find(second), 12, "1.000000 0.0\r");
  expectInputError(writeFile("cr.ply", split), "ASCII PLY element 'vertex' row 2 of 8: too few values");
  // In the header only "\r\n" is a line end both read alike.
  std::string header = cube;
  header.replace(header.find("\nproperty float y"), 1, "\r");
  expectInputError(writeFile("cr_header.ply", header), "a carriage return or form feed inside a PLY header line");
}

TEST(MeshErrors, PlyValuesAreReadAsWritten) {
  // assimp reads what it can of an integer value (a face index "1.7" was 1) and a missing
  // coordinate as 0 (a vertex element without z loaded a flat shape, its faces then dropped as
  // degenerate).
  const std::string cube = cubePlyAscii();
  const std::string face = "3 1 6 5";
  ASSERT_NE(cube.rfind(face), std::string::npos);
  std::string fraction = cube;
  fraction.replace(fraction.rfind(face), face.size(), "3 1 6 5.0");
  expectInputError(writeFile("fraction.ply", fraction),
                   "row 12 of 12: property 'vertex_indices': '5.0' is not a whole number; expected integers for its integer type");
  std::string flat = cube;
  flat.replace(flat.find("property float z"), 16, "property float w");
  expectInputError(writeFile("flat.ply", flat), "header: element 'vertex' has no property 'z'; expected x, y and z");
  // An index with a sign: read as written.
  std::string plus = cube;
  plus.replace(plus.rfind(face), face.size(), "3 +1 6 5");
  EXPECT_EQ(loadMeshFile(writeFile("plus.ply", plus)).faceCount(), 12);
}

TEST(MeshErrors, PlyHeadersAreReadOneWay) {
  // A count with letters after it, a second format line, an element twice or with no property:
  // the check and assimp could read such a header differently (fuzz_mesh_ply: a SEGV in assimp).
  const std::string cube = cubePlyAscii();
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string s = cube;
    return s.replace(s.find(from), from.size(), to);
  };
  expectInputError(writeFile("count.ply", edited("element vertex 8\n", "element vertex 8ply\n")),
                   "header line 4: expected 'element NAME COUNT'");
  expectInputError(writeFile("format2.ply", edited("comment kinvis test\n", "format binary_little_endian 1.0\n")),
                   "header line 3: a second format line");
  expectInputError(writeFile("version.ply", edited("ascii 1.0", "ascii 0.0")), "expected 'format ascii|");
  expectInputError(writeFile("twice.ply", edited("element face", "element vertex 2\nproperty float x\nelement face")),
                   "element 'vertex' declared twice");
  expectInputError(writeFile("empty_element.ply", edited("comment kinvis test\n", "element nothing 3\n")),
                   "element 'nothing' has no properties");
  // assimp read a count from the digits that began a name, and allocated 43 GB.
  expectInputError(writeFile("digits.ply", edited("element face", "element 22222222222222222222face")),
                   "element name '22222222222222222222face' does not start with a letter");
  expectInputError(writeFile("property.ply", edited("property float y", "property float 7y")),
                   "property name '7y' does not start with a letter");
  expectInputError(writeFile("property2.ply", edited("property float y", "property float y z")),
                   "expected 'property TYPE NAME'");
}

TEST(MeshErrors, PlyFaceWithNoVertices) {
  const std::string ascii = replaceLast(cubePlyAscii(), "3 1 6 5", "0");
  expectInputError(writeFile("noverts.ply", ascii), "face with no vertices");
  std::string binary = cubePlyBinary(false);
  binary[plyHeader("binary_little_endian").size() + 96] = 0;  // first face's count byte
  expectInputError(writeFile("noverts_bin.ply", binary), "face 1 has no vertices");
}

TEST(MeshErrors, PlyUnknownFormat) {
  std::string s = cubePlyBinary(false);
  s.replace(s.find("binary_little_endian"), 20, "binary_middle_endian");
  expectInputError(writeFile("middle.ply", s), "unknown PLY format");
}

TEST(MeshErrors, TruncatedAsciiPly) {
  const std::string full = cubePlyAscii();
  expectInputError(writeFile("trunc_ascii.ply", full.substr(0, full.size() - 20)),
                   "ASCII PLY element 'face' row 10 of 12: truncated");
  expectInputError(writeFile("trunc_ascii2.ply", full.substr(0, full.size() - 3)), "truncated");
}

TEST(MeshErrors, TruncatedOff) {
  const std::string full = cubeOff();
  expectInputError(writeFile("trunc.off", full.substr(0, full.rfind("4 1 2"))),
                   "truncated: expected 6 faces, found 5");
  expectInputError(writeFile("trunc2.off", full.substr(0, full.size() - 3)), "fewer than 4 indices");
  expectInputError(writeFile("trunc3.off", "OFF\n8 6\n"), "expected vertex, face and edge counts");
  // Without the edge count assimp took the first vertex's x for it, every vertex shifted by one.
  std::string noEdges = full;
  noEdges.replace(noEdges.find("8 6 0\n"), 6, "8 6\n");
  expectInputError(writeFile("noedges.off", noEdges),
                   "line 2: the counts line holds 2 numbers; expected vertex, face and edge counts on one line");
  std::string oneLine = full;
  oneLine.replace(0, 10, "OFF 8 6 0\n");
  EXPECT_EQ(loadMeshFile(writeFile("oneline.off", oneLine)).faceCount(), 12);
}

TEST(MeshErrors, OffFacesAreTheLinesAssimpReads) {
  // assimp's OFF reader takes the body line by line (a line ends at '\n', '\r' or '\f'; empty
  // lines vanish) and drops, without a word, a face line that is blank or a comment, and a face
  // of more than 9 corners: the surface had a hole, and the last face was never read.
  const std::string cube = cubeOff();
  const std::string second = "4 4 5 6 7\n";
  ASSERT_NE(cube.find(second), std::string::npos);
  auto variant = [&](const std::string& between) {
    std::string s = cube;
    return s.replace(s.find(second), second.size(), second + between);
  };
  for (const char* between : {"", "\n", "\r\n\r\n", "\f"}) {
    const TriMesh mesh = loadMeshFile(writeFile("lines.off", variant(between)));
    EXPECT_EQ(mesh.faceCount(), 12) << ::testing::PrintToString(between);
  }
  for (const char* between : {" \n", "\t\n", "# a comment\n", "  # indented\r\n"})
    expectInputError(writeFile("blank.off", variant(between)), "a blank line or comment where face");
  // Comments before the first vertex are skipped by both.
  std::string header = cube;
  header.replace(header.find("8 6 0\n"), 6, "8 6 0\n# made by hand\n\n");
  EXPECT_EQ(loadMeshFile(writeFile("comment.off", header)).faceCount(), 12);
  // Ten corners: refused, where assimp left the face out.
  std::string decagon = "OFF\n10 1 0\n";
  for (int i = 0; i < 10; ++i)
    decagon += std::to_string(std::cos(0.628 * i)) + " " + std::to_string(std::sin(0.628 * i)) + " 0\n";
  decagon += "10 0 1 2 3 4 5 6 7 8 9\n";
  expectInputError(writeFile("decagon.off", decagon), "face 0 has 10 corners; the OFF reader takes at most 9");
  // A line longer than assimp's buffer would be read as two.
  std::string longLine = cube;
  longLine.insert(longLine.find(second) + second.size() - 1, std::string(4100, ' '));
  expectInputError(writeFile("long.off", longLine), "a line of 4109 characters; expected at most 4095");
}

TEST(MeshErrors, ObjLinesAreReadAsTheyAreWritten) {
  // assimp's OBJ reader decides what a line is by its first character and counts a vertex's
  // numbers by theirs. It skipped a vertex line indented by a blank and dropped a vertex of 5
  // numbers or with ".5" among them, so that every later index named the next vertex: with one
  // spare vertex at the end the cube loaded with an area of 16.5 instead of 6, without a word. A
  // face corner "01" or "+1" was read as two corners.
  const std::string cube = cubeObj() + "v 5 5 5\n";  // one vertex no face uses
  const std::string second = "v 1.000000 0.000000 0.000000\n";
  ASSERT_NE(cube.find(second), std::string::npos);
  const std::string face = "f 1 2 6 5\n";
  ASSERT_NE(cube.find(face), std::string::npos);
  auto with = [](std::string s, const std::string& from, const std::string& to) {
    return s.replace(s.find(from), from.size(), to);
  };
  auto area = [](const TriMesh& m) {
    double a = 0;
    for (int32_t f = 0; f < m.faceCount(); ++f) {
      const auto& t = m.triangles[f];
      a += 0.5 * double((m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm());
    }
    return a;
  };
  // Written in any of these ways, the cube loads whole, with its file order.
  const std::vector<std::string> sound = {
      cube,
      with(cube, second, "v 1 0 0 # a comment\n"),
      with(cube, second, "v 1 0 0#a comment\n"),     // the reader's number ends at the '#'
      with(cube, second, "v 1 0 0#5\n"),
      with(cube, second, "v 1 0 0 0.5 0.2 0.1\n"),    // a vertex colour
      with(cube, second, "v 2 0 0 2\n"),              // homogeneous
      with(cube, second, "v\t1\t0\t0\n"),
      with(cube, second, "v 1 \\\n0 0\n"),            // continued
      with(cube, second, "v +1 -0 0e0\n"),
      with(cube, face, "f 1/1 2/2 6/3 5/4\n") + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n",
      with(cube, face, "f -8 -7 -3 -4\n"),            // counted back from the last vertex so far
      with(cube, face, "f 1 2 6 5   \n"),
      "cstype bspline\nv 9 9 9\nend\n" + cube,       // curves are skipped, their vertices too
  };
  for (size_t k = 0; k < sound.size(); ++k) {
    const TriMesh mesh = loadMeshFile(writeFile("sound.obj", sound[k]));
    EXPECT_EQ(mesh.faceCount(), 12u) << k;
    EXPECT_NEAR(area(mesh), 6.0, 1e-5) << k;
    EXPECT_EQ(mesh.vertexOfFileVertex.size(), 9u) << k;
  }
  struct Bad {
    std::string text, message;
  };
  const std::vector<Bad> bad = {
      {with(cube, second, "  v 1 0 0\n"), "line 4: a 'v' line that begins with a blank, which kinvis's OBJ reader skips"},
      {with(cube, face, "\tf 1 2 6 5\n"), "line 13: a 'f' line that begins with a blank"},
      {with(cube, second, "v 1 0 0 1 1\n"), "line 4: a vertex of 5 numbers; expected x y z, x y z w or x y z r g b"},
      {with(cube, second, "v 1 0\n"), "line 4: a vertex of 2 numbers"},
      {with(cube, second, "v .5 0 0\n"), "line 4: '.5': kinvis's OBJ reader does not count a number that begins with '.'; expected a digit first (0.5)"},
      {with(cube, second, "v 1,5 0 0\n"), "line 4: '1,5' is not a number; expected a vertex's x y z"},
      {with(cube, second, "v 1x 0 0\n"), "line 4: '1x' is not a number"},
      {with(cube, second, "v 1e400 0 0\n"), "line 4: '1e400' is beyond any float; expected finite numbers"},
      {with(cube, second, "v 1 0 0 0\n"), "line 4: w is 0"},
      {with(cube, second, "v 1 0 0 # from 5 scans\n"), "line 4: numbers in the comment after a vertex's x y z"},
      {with(cube, second, "v 1 0 0#from 5 scans\n"), "line 4: numbers in the comment after a vertex's x y z"},
      {with(cube, second, "v 1 0 .#\n"), "line 4: '.#' is not a number"},
      {with(cube, second, "v 1." + std::string(4093, '0') + " 0 0\n"), "line 4: a number of 4095 characters; expected at most 4094"},
      {with(cube, face, "f 01 02 06 05\n"), "line 13: '01' is not a face corner (an index is 0 or begins with 0)"},
      {with(cube, face, "f +1 2 6 5\n"), "line 13: '+1' is not a face corner (an index is not a whole number)"},
      {with(cube, face, "f 0 2 6 5\n"), "line 13: '0' is not a face corner (an index is 0 or begins with 0)"},
      {with(cube, face, "f 1.0 2 6 5\n"), "line 13: '1.0' is not a face corner"},
      {with(cube, face, "f 1/1/1/1 2 6 5\n"), "line 13: '1/1/1/1' is not a face corner (more than three indices)"},
      {with(cube, face, "f 1/ 2 6 5\n"), "line 13: '1/' is not a face corner (an index is missing)"},
      {with(cube, face, "f 1 2 6 5 # side\n"), "line 13: a comment after a face's corners"},
      {with(cube, face, "f 1 2 6 5#side\n"), "line 13: '5#side' is not a face corner"},
      {with(cube, second, "vt 0.5\n"), "line 4: a texture coordinate of 1 numbers; expected u v or u v w"},
  };
  for (const Bad& b : bad) expectInputError(writeFile("bad.obj", b.text), b.message);
  // Line numbers count the file's lines, continued or ended by "\r\n".
  std::string crlf = with(cube, face, "f 1 2 6 5 # side\n");
  for (size_t p = 0; (p = crlf.find('\n', p)) != std::string::npos; p += 2) crlf.insert(p, "\r");
  expectInputError(writeFile("crlf.obj", crlf), "line 13: a comment after");
  expectInputError(writeFile("continued.obj", with(with(cube, second, "v 1 \\\n0 0\n"), face, "f 1 2 6 5 # side\n")),
                   "line 14: a comment after");
}

TEST(MeshErrors, ObjMaterialLibrariesAreNotRead) {
  // kinvis uses no materials; a .mtl with a slip in it made assimp refuse the whole mesh
  // ("Cannot parse string "" as a real number"), and `mtllib .` gave "File read error".
  for (const char* mtl : {"newmtl red\nKd 1 0\n", "newmtl red\nTf\n", "\x01\x02 binary \xff\n"}) {
    writeFile("slip.mtl", mtl);
    const TriMesh mesh = loadMeshFile(writeFile("slip.obj", "mtllib slip.mtl\nusemtl red\n" + cubeObj()));
    EXPECT_EQ(mesh.faceCount(), 12) << mtl;
  }
  EXPECT_EQ(loadMeshFile(writeFile("dot.obj", "mtllib .\n" + cubeObj())).faceCount(), 12);
}

TEST(MeshErrors, GltfFeaturesAssimpWouldMisreadAreRefused) {
  // assimp reads positions as floats whatever their type (quantized ones came out as the float of
  // their bits) and ignores an extension it does not know even where the file requires it.
  const std::string cube = cubeGltf();
  const std::string floats = R"("componentType": 5126, "count": 8)";
  ASSERT_NE(cube.find(floats), std::string::npos);
  std::string quantized = cube;
  quantized.replace(quantized.find(floats), floats.size(), R"("componentType": 5123, "count": 8)");
  expectInputError(writeFile("quantized.gltf", quantized),
                   "mesh 0 primitive 0: positions of componentType 5123 (quantized, KHR_mesh_quantization)");
  std::string meshopt = cube;
  meshopt.replace(meshopt.find("\"scene\": 0"), 10, R"("scene": 0, "extensionsRequired": ["EXT_meshopt_compression"])");
  expectInputError(writeFile("meshopt.gltf", meshopt),
                   "the file requires the glTF extension EXT_meshopt_compression, which kinvis's glTF reader does not support");
  std::string transform = cube;  // an extension assimp knows, required: loads
  transform.replace(transform.find("\"scene\": 0"), 10, R"("scene": 0, "extensionsRequired": ["KHR_texture_transform"])");
  EXPECT_EQ(loadMeshFile(writeFile("transform.gltf", transform)).faceCount(), 24);
}

TEST(MeshErrors, GltfBuffersAreRegularFilesNamedByUri) {
  // assimp opened a buffer named after a FIFO to see whether it exists, and waited forever.
  const std::string fifo = (tmpDir() / "buffer.fifo").string();
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expectInputError(writeFile("fifo.gltf", cubeGltfJson("buffer.fifo")), "could not open referenced file \"buffer.fifo\"");
  writeFile("buffer.bin", cubeGltfBuffer());
  EXPECT_EQ(loadMeshFile(writeFile("file.gltf", cubeGltfJson("buffer.bin"))).faceCount(), 24);  // two cubes
  // A URI is percent-encoded: "my%20cube.bin" names "my cube.bin" (assimp looked for the former).
  writeFile("my cube.bin", cubeGltfBuffer());
  EXPECT_EQ(loadMeshFile(writeFile("encoded.gltf", cubeGltfJson("my%20cube.bin"))).faceCount(), 24);
}

TEST(MeshErrors, TruncatedAsciiStl) {
  const std::string full = cubeStlAscii();
  expectInputError(writeFile("trunc_ascii.stl", full.substr(0, full.find("endloop", full.size() / 2))),
                   "ASCII STL: truncated: the file ends inside a facet");
  expectInputError(writeFile("trunc_ascii2.stl", full.substr(0, full.rfind("endsolid"))),
                   "ASCII STL: truncated: the file ends before endsolid");
  std::string twoVertices = full;
  twoVertices.erase(twoVertices.find("   vertex"), twoVertices.find("\n", twoVertices.find("   vertex")) + 1 - twoVertices.find("   vertex"));
  expectInputError(writeFile("two_vertices.stl", twoVertices), "facet 1 has 2 vertices; expected 3");
}

TEST(MeshErrors, AsciiStlVerticesHaveThreeNumbers) {
  // assimp's message for a missing coordinate quoted the rest of the file as one line.
  std::string s = cubeStlAscii();
  const size_t second = s.find("vertex", s.find("vertex") + 1);
  s.replace(s.find('\n', second) - 9, 9, "");  // "   vertex 1.000000 0.000000" and no z
  expectInputError(writeFile("short.stl", s), "ASCII STL: vertex 2 of facet 1 has 2 coordinates; expected 3 numbers");
  std::string letters = cubeStlAscii();
  letters.replace(letters.find("vertex") + 7, 8, "one");
  expectInputError(writeFile("letters.stl", letters), "vertex 1 of facet 1: 'one' is not a number; expected 3 numbers");
  // A decimal comma is a point to assimp's number parser: read as written (the cube half as wide).
  std::string comma = cubeStlAscii();
  for (size_t p = 0; (p = comma.find("vertex 1.000000 ", p)) != std::string::npos;) comma.replace(p, 16, "vertex 0,500000 ");
  EXPECT_NEAR(loadMeshFile(writeFile("comma.stl", comma)).bounds().hi.x(), 0.5f, 1e-6);
  // Keywords in upper case: assimp took the file for a binary STL of 1,163,153,989 triangles.
  std::string upper = cubeStlAscii();
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  expectInputError(writeFile("upper.stl", upper), "line 1: ASCII STL with keywords not in lower case ('SOLID')");
  // Lines ended by a carriage return alone are lines to both.
  std::string cr = cubeStlAscii();
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  EXPECT_EQ(loadMeshFile(writeFile("cr.stl", cr)).faceCount(), 12);
}

TEST(MeshErrors, TruncatedBinaryStl) {
  const std::string full = cubeStlBinary();
  expectInputError(writeFile("trunc.stl", full.substr(0, full.size() - 1)),
                   "header declares 12 triangles, expected 684 bytes");
  expectInputError(writeFile("trunc2.stl", full.substr(0, 90)), "truncated binary STL");
  // A binary header may begin with "solid" (CAD programs write their name there): still binary.
  expectInputError(writeFile("solid.stl", "solid part" + full.substr(10, 80)), "truncated binary STL");
  expectInputError(writeFile("short.stl", full.substr(0, 40)), "84-byte header");
  // assimp takes a file for binary only at exactly its declared length: bytes after the
  // triangles were "Failed to determine STL storage representation".
  expectInputError(writeFile("long.stl", full + std::string(7, '\0')),
                   "byte 684: binary STL of 691 bytes: its header declares 12 triangles, which end at byte 684; expected no bytes after them");
}

TEST(MeshErrors, GlbChunkLengthsMustFit) {
  const std::string glb = cubeGlb();
  expectInputError(writeFile("trunc.glb", glb.substr(0, glb.size() - 4)), "truncated GLB");
  std::string hugeJson = glb;
  hugeJson[12 + 3] = char(0x60);  // JSON chunk length ~1.6 GB: assimp would try to allocate it
  expectInputError(writeFile("hugejson.glb", hugeJson), "GLB chunk 0 declares");
  std::string v1 = glb;
  v1[4] = 1;
  expectInputError(writeFile("v1.glb", v1), "expected 2 (glTF 2.0)");
}

TEST(MeshErrors, GltfTrianglesAssimpWouldDropAreRefused) {
  // The cube drawn twice loads as 24 triangles. assimp drops, without a word, a triangle with an
  // index beyond its POSITION accessor (here the last vertex, when the accessor holds 7), and the
  // indices past a multiple of 3: the surface had holes.
  EXPECT_EQ(loadMeshFile(writeFile("cube.gltf", cubeGltf())).faceCount(), 24);
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string s = cubeGltf();
    return s.replace(s.find(from), from.size(), to);
  };
  const auto touching = std::count_if(kCubeTriangles.begin(), kCubeTriangles.end(), [](const auto& t) {
    return std::find(t.begin(), t.end(), 7) != t.end();
  });
  ASSERT_GT(touching, 0);
  expectInputError(writeFile("short_positions.gltf", edited(R"("count": 8)", R"("count": 7)")),
                   "the primitives declare 12 triangles but " + std::to_string(touching) +
                       " have an index beyond their primitive's POSITION accessor");
  expectInputError(writeFile("indices_35.gltf", edited(R"("count": 36)", R"("count": 35)")),
                   "mesh 0 primitive 0: 35 indices for triangles; expected a multiple of 3");
  std::string glb = glbContainer(replaceLast(cubeGltfJson(""), R"("count": 8)", R"("count": 7)"), cubeGltfBuffer());
  expectInputError(writeFile("short_positions.glb", glb), "have an index beyond their primitive's POSITION accessor");
  // An unused mesh and a strip are no business of the check.
  const std::string used = R"("indices": 1, "mode": 4}]})";
  EXPECT_EQ(loadMeshFile(writeFile("unused.gltf", edited(used, used + R"(, {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 5}]})")))
                .faceCount(),
            24);
}

TEST(MeshErrors, NotAMesh) {
  const std::string text = "hello, this is a shopping list\nmilk\neggs\n";
  expectInputError(writeFile("text.ply", text), "not a PLY file");
  expectInputError(writeFile("text.obj", text), "no triangles");
  expectInputError(writeFile("text.off", text), "not an OFF file");
  expectInputError(writeFile("text.gltf", text), "glTF JSON is not well formed");
  expectInputError(writeFile("text.glb", text), "not a GLB file");
  expectInputError(writeFile("text.stl", text), "truncated binary STL");
}

TEST(MeshErrors, NanCoordinates) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string ply = plyHeader("binary_little_endian");
  for (int v = 0; v < 8; ++v)
    for (int k = 0; k < 3; ++k) put(ply, v == 5 && k == 1 ? nan : kCubeVertices[v][k]);
  for (auto& t : kCubeTriangles) {
    put<uint8_t>(ply, 3);
    for (int i : t) put<int32_t>(ply, i);
  }
  expectInputError(writeFile("nan.ply", ply), "NaN");

  std::string stl = cubeStlBinary();
  std::memcpy(&stl[84 + 12], &nan, 4);  // first corner of the first facet
  expectInputError(writeFile("nan.stl", stl), "NaN");
}

TEST(MeshErrors, ShapesTooLargeOrSmallForSinglePrecision) {
  // A cube 1e25 across simulated to NaN positions; one 1e-39 across made the spatial order's
  // scale infinite (fuzz_mesh_stl). Both are refused with the size, from any reader.
  for (const double scale : {1e25, 1e-39, 1e-20}) {
    std::string stl(80, ' ');
    put<uint32_t>(stl, uint32_t(std::size(kCubeTriangles)));
    for (auto& t : kCubeTriangles) {
      for (int k = 0; k < 3; ++k) put(stl, 0.f);
      for (int i : t)
        for (int k = 0; k < 3; ++k) put(stl, float(kCubeVertices[i][k] * scale));
      put<uint16_t>(stl, 0);
    }
    expectInputError(writeFile("scaled.stl", stl), "world units across; expected between 1e-18 and 1e+18");
  }
  // A shape 1.4e17 across (inside the range) loads.
  const std::string obj = "v 0 0 0\nv 1e17 0 0\nv 0 1e17 0\nf 1 2 3\n";
  EXPECT_NO_THROW(loadMeshFile(writeFile("large.obj", obj)));
}

TEST(MeshErrors, IndexOutOfRange) {
  expectInputError(writeFile("range.obj", cubeObj() + "f 1 2 99\n"),
                   "line 17: vertex index 99 out of range; the file has 8 vertices");
  expectInputError(writeFile("back.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"),
                   "line 3: vertex index -3 reaches before the first vertex: 2 vertices precede this line");
  std::string off = cubeOff();
  off.replace(off.rfind("4 1 2 6 5"), 9, "4 1 2 6 50");
  expectInputError(writeFile("range.off", off), "face 5: vertex index '50' out of range; expected 0..7");
  std::string ply = cubePlyAscii();
  ply.replace(ply.rfind("3 1 6 5"), 7, "3 1 6 55");
  expectInputError(writeFile("range.ply", ply), "row 12 of 12: vertex index 55 out of range; expected 0..7");
  // Binary: the face and the byte (assimp said "aiMesh::mFaces[10]::mIndices[1] is out of range").
  for (const bool big : {false, true}) {
    std::string binary = cubePlyBinary(big);
    const size_t face11 = binary.size() - 2 * 13;  // each face: a count byte and three int32
    binary[face11 + 1 + 4 + (big ? 3 : 0)] = 9;
    expectInputError(writeFile("range_binary.ply", binary), "face 11 of 12: vertex index 9 out of range; expected 0..7");
    binary[face11 + 1 + 4 + (big ? 0 : 3)] = char(0xff);  // now negative
    expectInputError(writeFile("range_binary.ply", binary), "face 11 of 12: vertex index below 0 out of range");
  }
}

TEST(MeshErrors, OnlyDegenerateTriangles) {
  expectInputError(writeFile("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
                   "no non-degenerate triangles");
}

TEST(MeshErrors, OnlyPointsAndLines) {
  expectInputError(writeFile("lines.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nl 1 2\nl 2 3\np 1\n"), "no triangles");
}

}  // namespace
}  // namespace kinvis

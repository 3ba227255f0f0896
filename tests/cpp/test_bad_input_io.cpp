// The mesh readers on broken and extreme files: exact doubles in every
// format, non-finite values kept for validation to name, malformed files
// reported with their line, never a crash.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "cuv/errors.h"
#include "cuv/io/mesh_file.h"
#include "test_support.h"

namespace {

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = cuv_test::scratch_path("bad_io", name);
  cuv_test::write_text_file(path, bytes);
  return path;
}

using cuv_test::input_error;

// 1e12 + 1/3: float32 cannot tell it from 1e12, a double keeps it to 1e-4.
const double kBig = 1e12 + 1.0 / 3.0;

TEST(BadInputIo, OffAndAsciiPlyKeepDoublePrecision) {
  const std::string off = write_bytes("big.off",
                                      "OFF\n# a comment\n3 1 0\n0 0 0\n1e12 0 0  # another\n"
                                      "1000000000000.3333 7e-13 0\n3 0 1 2\n");
  const cuv::PolygonMesh a = cuv::read_mesh(off);
  EXPECT_EQ(a.vertices(2, 0), 1000000000000.3333);
  EXPECT_EQ(a.vertices(2, 1), 7e-13);
  const std::string ply = write_bytes(
      "big.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float nx\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "end_header\n9 0 0 0\n9 1e12 0 0\n9 1000000000000.3333 7e-13 0\n3 0 1 2 7\n");
  const cuv::PolygonMesh b = cuv::read_mesh(ply);
  EXPECT_EQ(b.vertices(2, 0), 1000000000000.3333);
  ASSERT_EQ(b.faces.size(), 1u);
  EXPECT_EQ(b.faces[0], (std::vector<int>{0, 1, 2}));
}

TEST(BadInputIo, CountsOnTheOffHeaderLine) {
  const cuv::PolygonMesh m = cuv::read_mesh(write_bytes("inline.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(m.vertices.rows(), 3);
  EXPECT_EQ(m.faces.size(), 1u);
}

std::string binary_ply(bool big_endian) {
  std::string header = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    const uint16_t one = 1;
    const bool host_big = *reinterpret_cast<const unsigned char*>(&one) == 0;
    if (host_big != big_endian) std::reverse(b.begin(), b.end());
    header += b;
  };
  const double xy[3][2] = {{0, 0}, {kBig, 0}, {0, kBig}};
  for (const auto& p : xy) {
    put(&p[0], 8);
    put(&p[1], 8);
    const float z = 0.5f;
    put(&z, 4);
  }
  const unsigned char three = 3;
  header += static_cast<char>(three);
  for (int32_t i : {0, 1, 2}) put(&i, 4);
  return header;
}

TEST(BadInputIo, BinaryPlyInBothByteOrdersKeepsDoubles) {
  for (bool big : {false, true}) {
    const cuv::PolygonMesh m = cuv::read_mesh(write_bytes(big ? "be.ply" : "le.ply", binary_ply(big)));
    ASSERT_EQ(m.vertices.rows(), 3);
    EXPECT_EQ(m.vertices(1, 0), kBig);
    EXPECT_EQ(m.vertices(2, 1), kBig);
    EXPECT_EQ(m.vertices(2, 2), 0.5);
    EXPECT_EQ(m.faces[0], (std::vector<int>{0, 1, 2}));
  }
}

TEST(BadInputIo, NonFiniteCoordinatesAreKept) {
  for (const std::string& name : {"nan.obj", "nan.off", "nan.ply"}) {
    std::string text;
    if (name == "nan.obj") text = "v 0 0 0\nv nan 0 0\nv 0 -inf 0\nf 1 2 3\n";
    if (name == "nan.off") text = "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 -inf 0\n3 0 1 2\n";
    if (name == "nan.ply")
      text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\nnan 0 0\n0 -inf 0\n3 0 1 2\n";
    const cuv::PolygonMesh m = cuv::read_mesh(write_bytes(name, text));
    EXPECT_TRUE(std::isnan(m.vertices(1, 0))) << name;
    EXPECT_EQ(m.vertices(2, 1), -INFINITY) << name;
    EXPECT_EQ(m.faces.size(), 1u) << name;
  }
}

TEST(BadInputIo, MalformedFilesNameTheLine) {
  const std::string obj = write_bytes("short_v.obj", "v 0 0 0\nv 1 0\nf 1 2 3\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(obj); }), obj + ": line 2: a `v` line needs x, y and z");
  const std::string ref = write_bytes("ref.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/3\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(ref); }),
            ref + ": face 0 (line 4) has the unreadable vertex reference \"x/3\"");
  const std::string zero = write_bytes("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(zero); }).find("unreadable vertex reference \"0\""), std::string::npos);
  const std::string off = write_bytes("word.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(off); }),
            off + ": not a readable off file: line 4: vertex 1 has \"zero\" where a number belongs");
  const std::string cut = write_bytes("cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(cut); }), cut + ": not a readable off file: the file ends at vertex 2 of 3");
  const std::string ply = write_bytes("cut.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nend_header\n0 0 0\n1 0 0\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(ply); }), ply + ": not a readable ply file: the data ends inside vertex 2 of 3");
  const std::string noxyz = write_bytes("noxyz.ply",
                                        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nend_header\n0\n");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(noxyz); }),
            noxyz + ": not a readable ply file: the vertex element has no x, y and z properties");
  const std::string huge = write_bytes("huge.ply",
                                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uint int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(huge); }).find("more than the file holds"), std::string::npos);
}

TEST(BadInputIo, HugeHeaderCountsDoNotAllocate) {
  const std::string off = write_bytes("count.off", "OFF\n2000000000 2000000000 0\n0 0 0\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(off); }).find("the file ends at vertex 1 of 2000000000"), std::string::npos);
  const std::string ply = write_bytes("count.ply",
                                      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
                                      "property double x\nproperty double y\nproperty double z\nelement junk 2000000000\n"
                                      "end_header\n");
  EXPECT_NE(input_error([&] { cuv::read_mesh(ply); }).find("the data ends inside vertex 0"), std::string::npos);
}

// 4 bytes of a binary OFF, little-endian.
std::string le32(const void* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  const uint16_t one = 1;
  if (*reinterpret_cast<const unsigned char*>(&one) == 0) std::reverse(b, b + 4);
  return std::string(reinterpret_cast<const char*>(b), 4);
}
std::string le32(int32_t i) { return le32(&i); }

// A binary OFF as OpenMesh writes it: little-endian int32 counts, float32
// coordinates (a normal after each vertex for "NOFF"), int32 face lists.
std::string binary_off(const std::string& header, const std::vector<std::vector<float>>& vertices,
                       const std::vector<std::vector<int32_t>>& faces, int32_t n_faces = -1) {
  std::string out = header + "\n" + le32(static_cast<int32_t>(vertices.size())) +
                    le32(n_faces >= 0 ? n_faces : static_cast<int32_t>(faces.size())) + le32(0);
  for (const auto& v : vertices)
    for (const float& x : v) out += le32(&x);
  for (const auto& f : faces) {
    out += le32(static_cast<int32_t>(f.size()));
    for (int32_t i : f) out += le32(i);
  }
  return out;
}

TEST(BadInputIo, BinaryOffAsOpenMeshWritesIt) {
  const std::vector<std::vector<int32_t>> faces = {{0, 1, 2}, {0, 2, 3, 1}};
  const std::string plain =
      write_bytes("plain.off", binary_off("OFF BINARY", {{0, 0, 0}, {1.5f, 0, 0}, {0, 2, 0}, {0, 0, 0.25f}}, faces));
  const std::string normals = write_bytes(
      "normals.off", "# CGAL's tools write comments first\n" +
                         binary_off("NOFF BINARY", {{0, 0, 0, 0, 0, 1}, {1.5f, 0, 0, 0, 0, 1}, {0, 2, 0, 0, 0, 1},
                                                    {0, 0, 0.25f, 0, 0, 1}},
                                    faces));
  for (const std::string& path : {plain, normals}) {
    const cuv::PolygonMesh m = cuv::read_mesh(path);
    ASSERT_EQ(m.vertices.rows(), 4) << path;
    EXPECT_EQ(m.vertices(1, 0), 1.5) << path;
    EXPECT_EQ(m.vertices(2, 1), 2.0) << path;
    EXPECT_EQ(m.vertices(3, 2), 0.25) << path;
    ASSERT_EQ(m.faces.size(), 2u) << path;
    EXPECT_EQ(m.faces[1], (std::vector<int>{0, 2, 3, 1})) << path;
  }
}

TEST(BadInputIo, BinaryOffCountsAreCheckedAgainstTheBytes) {
  const std::vector<std::vector<float>> corners = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  // a face of 2^29 vertices in a few bytes (OpenMesh's reader took 2 GB on such a file, tests/fuzz)
  const std::string face =
      write_bytes("huge_face.off", binary_off("OFF BINARY", corners, {}, 1) + le32(1 << 29) + le32(0));
  EXPECT_EQ(input_error([&] { cuv::read_mesh(face); }), face + ": not a readable binary off file: the file ends inside face 0");
  const std::string count = write_bytes("face_count.off", binary_off("OFF BINARY", corners, {{0, 1, 2}}, 2000000000));
  EXPECT_EQ(input_error([&] { cuv::read_mesh(count); }),
            count + ": not a readable binary off file: the file ends at face 1 of 2000000000");
  const std::string vertices =
      write_bytes("vertex_count.off", "OFF BINARY\n" + le32(2147483647) + le32(1) + le32(0) + le32(0));
  EXPECT_EQ(input_error([&] { cuv::read_mesh(vertices); }),
            vertices + ": not a readable binary off file: the file ends at vertex 0 of 2147483647");
  const std::string negative = write_bytes("negative.off", "OFF BINARY\n" + le32(-3) + le32(1) + le32(0));
  EXPECT_EQ(input_error([&] { cuv::read_mesh(negative); }),
            negative + ": not a readable binary off file: negative counts (-3 vertices, 1 faces)");
  const std::string two = write_bytes("two.off", binary_off("OFF BINARY", corners, {{0, 1}}));
  EXPECT_EQ(input_error([&] { cuv::read_mesh(two); }), two + ": face 0 has 2 vertices");
  // the fuzzer's file itself: "OFFBINARY" and no line after it
  const std::string fuzzed = write_bytes(
      "fuzzed.off", std::string("OFFBINARY\xf6\xc6\xcb\xdf\xcd\xdf\xcf\xed" "0 iiii", 23) + std::string(28, '\0') +
                        "\x7f" + std::string(13, '\0') + "OFF 70");
  EXPECT_EQ(input_error([&] { cuv::read_mesh(fuzzed); }), fuzzed + ": not a readable off file: the file ends after its header");
}

}  // namespace

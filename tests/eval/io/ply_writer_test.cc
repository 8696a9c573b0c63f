#include "eval/io/ply_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "eval/io/output_file.h"

namespace binpick::eval {
namespace {

std::vector<PlyPoint> SamplePoints() {
  return {{core::Vec3(0.125, -0.25, 0.5), 3, 0.0}, {core::Vec3(-0.3, 0.2, 0.0123), 2, 0.05}};
}

std::string Header(const std::string& ply) { return ply.substr(0, ply.find("end_header\n") + 11); }

TEST(PlyWriter, AsciiHeaderAndRows) {
  const std::string ply = PlyToString(SamplePoints(), PlyFormat::kAscii, {"seed 7"});
  EXPECT_EQ(Header(ply),
            "ply\nformat ascii 1.0\ncomment seed 7\nelement vertex 2\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property uchar cameras\nproperty float depth_spread\nend_header\n");
  std::istringstream body(ply.substr(Header(ply).size()));
  double x, y, z, spread;
  int cameras;
  body >> x >> y >> z >> cameras >> spread;
  EXPECT_EQ(x, 0.125);
  EXPECT_EQ(y, -0.25);
  EXPECT_EQ(z, 0.5);
  EXPECT_EQ(cameras, 3);
  body >> x >> y >> z >> cameras >> spread;
  EXPECT_NEAR(z, 0.0123, 1e-8);
  EXPECT_EQ(cameras, 2);
  EXPECT_NEAR(spread, 0.05, 1e-8);
  EXPECT_FALSE(body >> x);  // exactly two rows
}

TEST(PlyWriter, BinaryIsLittleEndianFloats) {
  const std::string ply = PlyToString(SamplePoints(), PlyFormat::kBinaryLittleEndian);
  const std::string header = Header(ply);
  EXPECT_NE(header.find("format binary_little_endian 1.0\n"), std::string::npos);
  ASSERT_EQ(ply.size(), header.size() + 2 * 17);
  // 0.125f = 0x3e000000: bytes 00 00 00 3e.
  const unsigned char* b = reinterpret_cast<const unsigned char*>(ply.data() + header.size());
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[3], 0x3e);
  EXPECT_EQ(b[12], 3);  // cameras
  float y2 = 0;
  std::memcpy(&y2, ply.data() + header.size() + 17 + 4, 4);  // host is little-endian here
  EXPECT_FLOAT_EQ(y2, 0.2f);
}

TEST(PlyWriter, EmptyCloudAndErrors) {
  const std::string ply = PlyToString({}, PlyFormat::kAscii);
  EXPECT_NE(ply.find("element vertex 0\n"), std::string::npos);
  EXPECT_EQ(ply, Header(ply));
  EXPECT_THROW(PlyToString({}, PlyFormat::kAscii, {"two\nlines"}), core::InputError);
  EXPECT_EQ(ParsePlyFormat("ascii"), PlyFormat::kAscii);
  EXPECT_EQ(ParsePlyFormat("binary"), PlyFormat::kBinaryLittleEndian);
  EXPECT_THROW(ParsePlyFormat("BINARY"), core::InputError);
}

TEST(PlyWriter, WritesFileAtomically) {
  const std::string path = ::testing::TempDir() + "ply_writer_test.ply";
  WritePlyFile(path, SamplePoints(), PlyFormat::kBinaryLittleEndian, {"x"});
  EXPECT_EQ(ReadFileOrThrow(path),
            PlyToString(SamplePoints(), PlyFormat::kBinaryLittleEndian, {"x"}));
  std::remove(path.c_str());
  EXPECT_ANY_THROW(WritePlyFile("/nonexistent-dir/x.ply", SamplePoints(), PlyFormat::kAscii));
}

}  // namespace
}  // namespace binpick::eval

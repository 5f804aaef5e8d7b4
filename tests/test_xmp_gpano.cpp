// The XMP GPano pose reader (align/xmp_gpano.h) on crafted files: a real JPEG (OpenCV-encoded)
// with the XMP APP1 segment inserted after SOI (attribute form), a real PNG with an iTXt chunk
// (element form), files without the tags, and corrupt XMP (truncated packet, a non-number, a
// value out of range, a segment running past the end, a compressed iTXt): each is ignored with a
// warning and never throws. The crafted files still decode as images.
// pagc-sanitize: XMP parser (untrusted bytes)
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "panorama/align/xmp_gpano.h"
#include "panorama/image_input.h"

using namespace pagc;
using namespace pagc::align;

namespace {

const std::string kAttrXmp =
    "<?xpacket begin='' id='W5M0MpCehiHzreSzNTczkc9d'?><x:xmpmeta xmlns:x=\"adobe:ns:meta/\"><rdf:RDF "
    "xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\"><rdf:Description rdf:about=\"\" "
    "xmlns:GPano=\"http://ns.google.com/photos/1.0/panorama/\" GPano:ProjectionType=\"equirectangular\" "
    "GPano:PoseHeadingDegrees=\"271.5\" GPano:PosePitchDegrees=\"-3.25\" GPano:PoseRollDegrees = '1.5'/>"
    "</rdf:RDF></x:xmpmeta><?xpacket end='w'?>";

const std::string kElementXmp =
    "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\"><rdf:RDF><rdf:Description>"
    "<GPano:PosePitchDegrees> 12 </GPano:PosePitchDegrees><GPano:PoseRollDegrees>-179.5</GPano:PoseRollDegrees>"
    "</rdf:Description></rdf:RDF></x:xmpmeta>";

std::vector<uint8_t> encoded(const char* ext) {
  cv::Mat img(32, 64, CV_8UC3, cv::Scalar(40, 90, 160));
  std::vector<uint8_t> b;
  EXPECT_TRUE(cv::imencode(ext, img, b));
  return b;
}

std::vector<uint8_t> jpeg_with_xmp(const std::string& xmp, int length_delta = 0) {
  std::vector<uint8_t> jpg = encoded(".jpg");
  const std::string hdr = std::string("http://ns.adobe.com/xap/1.0/") + '\0';
  const size_t len = 2 + hdr.size() + xmp.size() + length_delta;
  std::vector<uint8_t> seg = {0xFF, 0xE1, static_cast<uint8_t>(len >> 8), static_cast<uint8_t>(len & 0xFF)};
  seg.insert(seg.end(), hdr.begin(), hdr.end());
  seg.insert(seg.end(), xmp.begin(), xmp.end());
  jpg.insert(jpg.begin() + 2, seg.begin(), seg.end());
  return jpg;
}

uint32_t crc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

std::vector<uint8_t> png_with_itxt(const std::string& xmp, uint8_t compressed = 0) {
  std::vector<uint8_t> png = encoded(".png");
  std::vector<uint8_t> body = {'i', 'T', 'X', 't'};
  const std::string kw = "XML:com.adobe.xmp";
  body.insert(body.end(), kw.begin(), kw.end());
  body.insert(body.end(), {0, compressed, 0, 0, 0});  // NUL, flag, method, empty language, empty keyword
  body.insert(body.end(), xmp.begin(), xmp.end());
  const uint32_t len = static_cast<uint32_t>(body.size() - 4), crc = crc32(body.data(), body.size());
  std::vector<uint8_t> chunk = {static_cast<uint8_t>(len >> 24), static_cast<uint8_t>(len >> 16),
                                static_cast<uint8_t>(len >> 8), static_cast<uint8_t>(len)};
  chunk.insert(chunk.end(), body.begin(), body.end());
  chunk.insert(chunk.end(), {static_cast<uint8_t>(crc >> 24), static_cast<uint8_t>(crc >> 16),
                             static_cast<uint8_t>(crc >> 8), static_cast<uint8_t>(crc)});
  png.insert(png.begin() + 8 + 25, chunk.begin(), chunk.end());  // after the signature and IHDR
  return png;
}

TEST(XmpGPano, JpegAttributes) {
  const auto bytes = jpeg_with_xmp(kAttrXmp);
  const GPanoPose p = read_gpano_pose(bytes);
  EXPECT_TRUE(p.found_xmp);
  ASSERT_TRUE(p.has_pose());
  EXPECT_DOUBLE_EQ(*p.pitch_deg, -3.25);
  EXPECT_DOUBLE_EQ(*p.roll_deg, 1.5);
  EXPECT_DOUBLE_EQ(*p.heading_deg, 271.5);
  EXPECT_TRUE(p.warnings.empty()) << p.warnings[0];
  EXPECT_EQ(decode_panorama(bytes, "xmp.jpg").width, 64);  // still a valid JPEG
}

TEST(XmpGPano, PngElements) {
  const auto bytes = png_with_itxt(kElementXmp);
  const GPanoPose p = read_gpano_pose(bytes);
  ASSERT_TRUE(p.has_pose());
  EXPECT_DOUBLE_EQ(*p.pitch_deg, 12.0);
  EXPECT_DOUBLE_EQ(*p.roll_deg, -179.5);
  EXPECT_FALSE(p.heading_deg.has_value());
  EXPECT_TRUE(p.warnings.empty());
  EXPECT_EQ(decode_panorama(bytes, "xmp.png").width, 64);
}

TEST(XmpGPano, FilesWithoutTheTags) {
  for (const char* ext : {".jpg", ".png"}) {
    const GPanoPose p = read_gpano_pose(encoded(ext));
    EXPECT_FALSE(p.found_xmp) << ext;
    EXPECT_FALSE(p.has_pose()) << ext;
    EXPECT_TRUE(p.warnings.empty()) << ext;
  }
  const std::string other = "<x:xmpmeta><rdf:Description GPano:ProjectionType=\"equirectangular\"/></x:xmpmeta>";
  const GPanoPose q = read_gpano_pose(jpeg_with_xmp(other));
  EXPECT_TRUE(q.found_xmp);
  EXPECT_FALSE(q.has_pose());
  EXPECT_TRUE(q.warnings.empty());
  EXPECT_FALSE(read_gpano_pose({}).found_xmp);
  EXPECT_FALSE(read_gpano_pose({'G', 'I', 'F', '8'}).found_xmp);
}

void expect_ignored(const GPanoPose& p, const std::string& needle, const std::string& what) {
  EXPECT_FALSE(p.pitch_deg.has_value()) << what;
  ASSERT_FALSE(p.warnings.empty()) << what;
  EXPECT_NE(p.warnings[0].find(needle), std::string::npos) << what << ": " << p.warnings[0];
}

TEST(XmpGPano, CorruptXmpIsIgnoredWithAWarning) {
  expect_ignored(read_gpano_pose(jpeg_with_xmp(kAttrXmp.substr(0, kAttrXmp.size() / 2))), "truncated",
                 "half a packet");
  const std::string nan_pitch = "<x:xmpmeta><d GPano:PosePitchDegrees=\"ten\" GPano:PoseRollDegrees=\"2\"/></x:xmpmeta>";
  const GPanoPose a = read_gpano_pose(jpeg_with_xmp(nan_pitch));
  expect_ignored(a, "not a number", "pitch 'ten'");
  EXPECT_DOUBLE_EQ(a.roll_deg.value_or(NAN), 2.0);  // the good value is kept
  const std::string far = "<x:xmpmeta><d GPano:PosePitchDegrees=\"95\"/></x:xmpmeta>";
  expect_ignored(read_gpano_pose(png_with_itxt(far)), "out of range", "pitch 95");
  expect_ignored(read_gpano_pose(jpeg_with_xmp(kAttrXmp, 5000)), "past the end", "APP1 length too long");
  expect_ignored(read_gpano_pose(png_with_itxt(kElementXmp, 1)), "compressed", "compressed iTXt");
  // Garbage after a JPEG SOI: no markers, no packet, no throw.
  std::vector<uint8_t> junk = {0xFF, 0xD8, 0x00, 0x01, 0x02, 0x03, 0x04};
  EXPECT_FALSE(read_gpano_pose(junk).found_xmp);
}

}  // namespace

// Panorama loading on bad and unusual images (panorama/image_input.h): every refusal is a
// BadFile Error whose message names the file and the problem; grey, 16-bit and alpha images
// decode to the expected 8-bit RGB; a huge image is refused from its header, before decoding,
// with resident memory staying bounded. All images are generated here with OpenCV.
// pagc-sanitize: image decoding
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "base/error.h"
#include "panorama/image_input.h"

using namespace pagc;

namespace {

std::vector<uint8_t> encode(const cv::Mat& m, const std::string& ext, std::vector<int> params = {}) {
  std::vector<uint8_t> b;
  if (!cv::imencode(ext, m, b, params)) throw std::runtime_error("imencode " + ext + " failed");
  return b;
}

// A 2:1 BGR test image with distinct values per pixel and channel.
cv::Mat pattern(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(x * 7), uint8_t(y * 13), uint8_t(x + y));
  return m;
}

// The Error of decoding `bytes`, checked to be BadFile and to name the image; "" when it decodes.
std::string decode_error(const std::vector<uint8_t>& bytes, const ImageLoadOptions& o = {}) {
  try {
    decode_panorama(bytes, "pano.x", o);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadFile) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find("image 'pano.x'"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  return "";
}

#define EXPECT_REFUSED(bytes, text, ...)                              \
  do {                                                                \
    const std::string msg_ = decode_error(bytes, ##__VA_ARGS__);      \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message: " << msg_; \
  } while (0)

std::string temp_path(const std::string& name) {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  return std::string(b ? b : "/tmp") + "/test_image_input_" + std::to_string(getpid()) + "_" + name;
}

void write_file(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// Resident-memory figures of this process, in KiB (0 when /proc is unavailable).
long proc_status_kib(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line))
    if (line.rfind(k, 0) == 0) return std::strtol(line.c_str() + k.size(), nullptr, 10);
  return 0;
}
// Resets VmHWM to the current RSS (Linux >= 4.0), so a later VmHWM is the peak since now.
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  f.flush();
  return static_cast<bool>(f);
}

uint32_t crc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// A PNG of only its signature and an IHDR chunk claiming w×h (8-bit RGB), CRC correct.
std::vector<uint8_t> png_header_only(uint32_t w, uint32_t h) {
  std::vector<uint8_t> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (uint32_t v : {w, h})
    for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(v >> s));
  b.insert(b.end(), {8, 2, 0, 0, 0});
  const uint32_t c = crc32(b.data() + 12, 17);
  for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(c >> s));
  return b;
}

}  // namespace

TEST(ImageInput, RgbPngAndJpegDecodeToRgb) {
  const cv::Mat m = pattern(64, 32);
  const RgbImage png = decode_panorama(encode(m, ".png"), "p");
  ASSERT_EQ(png.width, 64);
  ASSERT_EQ(png.height, 32);
  ASSERT_EQ(png.rgb.size(), 64u * 32 * 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c)  // BGR in OpenCV, RGB out: exact for PNG
        ASSERT_EQ(png.rgb[(y * 64 + x) * 3 + c], m.at<cv::Vec3b>(y, x)[2 - c]) << x << "," << y << "," << c;
  const RgbImage jpg = decode_panorama(encode(m, ".jpg", {cv::IMWRITE_JPEG_QUALITY, 100}), "j");
  ASSERT_EQ(jpg.width, 64);
  ASSERT_EQ(jpg.height, 32);
  // JPEG is lossy (chroma subsampling): mean absolute error per channel ≤ 12 levels.
  double err = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) err += std::abs(int(jpg.rgb[(y * 64 + x) * 3 + c]) - int(m.at<cv::Vec3b>(y, x)[2 - c]));
  EXPECT_LE(err / (64 * 32 * 3), 12.0);
}

TEST(ImageInput, GreySixteenBitAndAlphaAreConverted) {
  // Grey (8-bit PNG and JPEG): R = G = B = the grey value.
  cv::Mat g(16, 32, CV_8UC1);
  for (int i = 0; i < 16 * 32; ++i) g.data[i] = uint8_t(i % 251);
  for (const char* ext : {".png", ".jpg"}) {
    const RgbImage r = decode_panorama(encode(g, ext, {cv::IMWRITE_JPEG_QUALITY, 100}), ext);
    ASSERT_EQ(r.width, 32) << ext;
    for (int i = 0; i < 16 * 32; ++i) {
      ASSERT_EQ(r.rgb[i * 3], r.rgb[i * 3 + 1]) << ext << " " << i;
      ASSERT_EQ(r.rgb[i * 3], r.rgb[i * 3 + 2]) << ext << " " << i;
      if (std::string(ext) == ".png") ASSERT_EQ(r.rgb[i * 3], g.data[i]) << i;
    }
  }
  // 16-bit RGB and grey PNG: v/257 rounded (65535 → 255, 257·k → k, 128 → 0).
  cv::Mat m16(4, 8, CV_16UC3);
  const uint16_t vals[] = {65535, 0, 257 * 100, 128, 257 * 200 + 129, 32767};
  for (int i = 0; i < 4 * 8 * 3; ++i) reinterpret_cast<uint16_t*>(m16.data)[i] = vals[i % 6];
  const RgbImage r16 = decode_panorama(encode(m16, ".png"), "16");
  ASSERT_EQ(r16.width, 8);
  const uint8_t want[] = {255, 0, 100, 0, 201, 127};
  for (int px = 0; px < 32; ++px)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(r16.rgb[px * 3 + c], want[(px * 3 + 2 - c) % 6]) << px << "," << c;
  cv::Mat g16(4, 8, CV_16UC1, cv::Scalar(257 * 77));
  const RgbImage rg16 = decode_panorama(encode(g16, ".png"), "g16");
  for (uint8_t v : rg16.rgb) ASSERT_EQ(v, 77);
  // RGBA (8- and 16-bit): alpha dropped, colour kept as stored (not premultiplied).
  cv::Mat a(8, 16, CV_8UC4, cv::Scalar(10, 20, 30, 0));  // fully transparent
  const RgbImage ra = decode_panorama(encode(a, ".png"), "a");
  ASSERT_EQ(ra.rgb.size(), 8u * 16 * 3);
  for (size_t i = 0; i < ra.rgb.size(); i += 3) {
    ASSERT_EQ(ra.rgb[i], 30);
    ASSERT_EQ(ra.rgb[i + 1], 20);
    ASSERT_EQ(ra.rgb[i + 2], 10);
  }
  cv::Mat a16(8, 16, CV_16UC4, cv::Scalar(257 * 1, 257 * 2, 257 * 3, 65535));
  const RgbImage ra16 = decode_panorama(encode(a16, ".png"), "a16");
  EXPECT_EQ(ra16.rgb[0], 3);
  EXPECT_EQ(ra16.rgb[2], 1);
}

TEST(ImageInput, NotAnImageEmptyAndOtherFormatsAreRefused) {
  EXPECT_REFUSED(std::vector<uint8_t>{}, "is empty (0 bytes)");
  const std::string text = "this is not an image\n";
  EXPECT_REFUSED(std::vector<uint8_t>(text.begin(), text.end()),
                 "is not a JPEG or PNG file (it begins with bytes 74 68 69 73 20 69 73 20)");
  EXPECT_REFUSED(std::vector<uint8_t>{0x89}, "is not a JPEG or PNG file (it begins with bytes 89)");
  // Formats OpenCV could decode but whose size is not checked before decoding: refused.
  const cv::Mat m = pattern(32, 16);
  EXPECT_REFUSED(encode(m, ".bmp"), "is not a JPEG or PNG file (it begins with bytes 42 4d");
  EXPECT_REFUSED(encode(m, ".ppm"), "is not a JPEG or PNG file");
  EXPECT_REFUSED(encode(m, ".tiff"), "is not a JPEG or PNG file");
}

TEST(ImageInput, CorruptAndTruncatedFilesAreRefused) {
  const cv::Mat m = pattern(64, 32);
  const std::vector<uint8_t> jpg = encode(m, ".jpg"), png = encode(m, ".png");
  ASSERT_EQ(decode_error(jpg), "");
  ASSERT_EQ(decode_error(png), "");

  // Signatures alone, or cut inside the header: no size to check.
  EXPECT_REFUSED(std::vector<uint8_t>(png.begin(), png.begin() + 8), "is a corrupt PNG file: no image size in its header");
  EXPECT_REFUSED(std::vector<uint8_t>(png.begin(), png.begin() + 20), "is a corrupt PNG file: no image size");
  EXPECT_REFUSED(std::vector<uint8_t>(jpg.begin(), jpg.begin() + 3), "is a corrupt JPEG file: no image size in its header");
  EXPECT_REFUSED(std::vector<uint8_t>(jpg.begin(), jpg.begin() + 40), "is a corrupt JPEG file: no image size");
  // A PNG whose first chunk is not IHDR.
  {
    auto b = png;
    b[12] = 'X';
    EXPECT_REFUSED(b, "is a corrupt PNG file: no image size in its header");
  }
  // Truncated JPEG: libjpeg would return the missing rows grey with only a warning.
  EXPECT_REFUSED(std::vector<uint8_t>(jpg.begin(), jpg.begin() + jpg.size() / 2),
                 "is a truncated JPEG file (no end-of-image marker after its data)");
  EXPECT_REFUSED(std::vector<uint8_t>(jpg.begin(), jpg.end() - 2), "is a truncated JPEG file");
  // Truncated PNG: libpng fails on the missing data.
  EXPECT_REFUSED(std::vector<uint8_t>(png.begin(), png.begin() + png.size() / 2),
                 "is a corrupt PNG file: the decoder rejected its data");
  // PNG with a damaged data chunk (CRC and zlib stream wrong).
  {
    auto b = png;
    for (size_t i = 60; i < 80 && i < b.size(); ++i) b[i] ^= 0x5a;
    EXPECT_REFUSED(b, "is a corrupt PNG file: the decoder rejected its data");
  }
  // JPEG with its quantisation/Huffman tables destroyed.
  {
    auto b = jpg;
    for (size_t i = 2; i + 1 < b.size(); ++i)
      if (b[i] == 0xFF && b[i + 1] == 0xC4) {  // DHT: make its class/id byte invalid
        b[i + 4] = 0x7f;
        break;
      }
    EXPECT_REFUSED(b, "is a corrupt JPEG file: the decoder rejected its data");
  }
  // Fill bytes (0xFF 0xFF ...) before a marker are legal: still decodes.
  {
    std::vector<uint8_t> b(jpg.begin(), jpg.begin() + 2);
    b.insert(b.end(), {0xFF, 0xFF, 0xFF});
    b.insert(b.end(), jpg.begin() + 2, jpg.end());
    EXPECT_EQ(decode_error(b), "");
  }
}

TEST(ImageInput, TooSmallAndNonTwoToOneAreRefused) {
  EXPECT_REFUSED(encode(pattern(1, 1), ".png"), "is 1x1, too small for a panorama");
  EXPECT_REFUSED(encode(pattern(1, 1), ".jpg"), "is 1x1, too small for a panorama");
  EXPECT_REFUSED(encode(pattern(6, 3), ".png"), "is 6x3, too small for a panorama");
  EXPECT_EQ(decode_error(encode(pattern(8, 4), ".png")), "");
  EXPECT_REFUSED(encode(pattern(100, 60), ".png"),
                 "is 100x60, not a 2:1 equirectangular panorama (use --force-resize to stretch it)");
  EXPECT_REFUSED(encode(pattern(64, 64), ".jpg"), "is 64x64, not a 2:1");
  ImageLoadOptions force;
  force.force_resize = true;
  const RgbImage r = decode_panorama(encode(pattern(100, 60), ".png"), "f", force);
  EXPECT_EQ(r.width, 100);
  EXPECT_EQ(r.height, 60);
}

TEST(ImageInput, HugeImageIsRefusedFromItsHeaderBeforeDecoding) {
  // Headers alone: refused on the size they claim (nothing to decode here anyway).
  EXPECT_REFUSED(png_header_only(20000, 10000),
                 "is 20000x10000, larger than the 134217728-pixel limit; downscale it first");
  EXPECT_REFUSED(png_header_only(0xffffffffu, 0xffffffffu), "is 4294967295x4294967295, larger than");
  ImageLoadOptions small;
  small.max_pixels = 64 * 32;
  EXPECT_REFUSED(encode(pattern(128, 64), ".jpg"), "is 128x64, larger than the 2048-pixel limit", small);
  EXPECT_EQ(decode_error(encode(pattern(64, 32), ".jpg"), small), "");

  // Real 20000×10000 files (grey; they compress to a few hundred KiB): refused with resident
  // memory bounded. OpenCV itself would decode them (2·10^8 pixels is under its own 2^30 limit),
  // allocating 200 MB grey, then 600 MB of RGB.
  std::vector<uint8_t> png, jpg;
  {
    cv::Mat big(10000, 20000, CV_8UC1, cv::Scalar(90));
    png = encode(big, ".png");
    jpg = encode(big, ".jpg");
  }
  ASSERT_LT(png.size(), 8u << 20);
  ASSERT_LT(jpg.size(), 8u << 20);
  const bool peak_ok = reset_peak_rss();
  const long rss_before = proc_status_kib("VmRSS");
  EXPECT_REFUSED(png, "is 20000x10000, larger than the 134217728-pixel limit");
  EXPECT_REFUSED(jpg, "is 20000x10000, larger than the 134217728-pixel limit");
  const std::string path = temp_path("huge.png");
  write_file(path, png);
  try {
    load_panorama(path);
    ADD_FAILURE() << "a 20000x10000 file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is 20000x10000, larger than"), std::string::npos) << e.what();
  }
  unlink(path.c_str());
  if (!peak_ok || rss_before == 0) GTEST_SKIP() << "no /proc/self/clear_refs or /proc/self/status: peak memory not checked";
  const long peak = proc_status_kib("VmHWM");
  // The files are read once (≤ 8 MiB); a decode would add ≥ 200 MB.
  EXPECT_LE(peak - rss_before, 32 * 1024) << "peak RSS grew by " << (peak - rss_before) << " KiB";
}

TEST(ImageInput, LoadPanoramaFileErrors) {
  auto load_error = [](const std::string& path, const ImageLoadOptions& o = {}) -> std::string {
    try {
      load_panorama(path, o);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadFile);
      EXPECT_NE(std::string(e.what()).find("'" + path + "'"), std::string::npos) << e.what();
      return e.what();
    }
    return "";
  };
  EXPECT_NE(load_error("/no/such/dir/room.jpg").find("cannot open image '/no/such/dir/room.jpg': No such file"),
            std::string::npos);
  EXPECT_NE(load_error("/").find("is not a regular file"), std::string::npos);
  const std::string empty = temp_path("empty.png");
  write_file(empty, {});
  EXPECT_NE(load_error(empty).find("is empty (0 bytes)"), std::string::npos);
  unlink(empty.c_str());
  // A file larger than any image within the pixel limit is not read.
  const std::string big = temp_path("big.png");
  {
    auto b = encode(pattern(32, 16), ".png");
    b.resize((17u << 20) + 10, 0);
    write_file(big, b);
  }
  ImageLoadOptions o;
  o.max_pixels = 1024;
  EXPECT_NE(load_error(big, o).find("is 17 MiB, larger than any image within the 1024-pixel limit"), std::string::npos);
  unlink(big.c_str());
  const std::string good = temp_path("good.png");
  write_file(good, encode(pattern(32, 16), ".png"));
  EXPECT_EQ(load_error(good), "");
  unlink(good.c_str());
}

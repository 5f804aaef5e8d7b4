#include "panorama/image_input.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.h"

namespace pagc {
namespace {

// What the header says, read without decoding: format, size, and (JPEG) whether an end-of-image
// marker follows the first scan. Only PNG and JPEG are accepted, and only when their size could be
// read here, so that no image is ever decoded before its size is checked against max_pixels
// (OpenCV's imdecode would decode BMP, TIFF, WebP, PNM... and allocate whatever they declare).
struct Header {
  enum Format { Unknown, Png, Jpeg } format = Unknown;
  int64_t width = 0, height = 0;
  bool size_known = false;
  bool jpeg_complete = false;  // an EOI marker after the first SOS
};

Header peek_header(const std::vector<uint8_t>& b) {
  Header h;
  static const uint8_t png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() >= 8 && std::equal(png_sig, png_sig + 8, b.begin())) {
    h.format = Header::Png;
    // The first chunk must be IHDR (13 bytes): width, height as big-endian uint32.
    if (b.size() >= 24 && b[12] == 'I' && b[13] == 'H' && b[14] == 'D' && b[15] == 'R') {
      h.width = (int64_t(b[16]) << 24) | (int64_t(b[17]) << 16) | (int64_t(b[18]) << 8) | b[19];
      h.height = (int64_t(b[20]) << 24) | (int64_t(b[21]) << 16) | (int64_t(b[22]) << 8) | b[23];
      h.size_known = true;
    }
    return h;
  }
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    h.format = Header::Jpeg;
    size_t i = 2;
    while (i + 1 < b.size()) {
      if (b[i] != 0xFF) return h;  // not at a marker: malformed
      if (b[i + 1] == 0xFF) {      // fill byte before a marker (allowed by the standard)
        ++i;
        continue;
      }
      const uint8_t marker = b[i + 1];
      if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length field
        i += 2;
        continue;
      }
      if (marker == 0xD9) return h;  // EOI before any scan
      if (i + 3 >= b.size()) return h;
      const size_t len = (size_t(b[i + 2]) << 8) | b[i + 3];
      if (len < 2) return h;
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof && !h.size_known) {
        if (i + 8 >= b.size()) return h;
        h.height = (int64_t(b[i + 5]) << 8) | b[i + 6];
        h.width = (int64_t(b[i + 7]) << 8) | b[i + 8];
        h.size_known = true;
      }
      if (marker == 0xDA) {  // start of scan: in entropy-coded data 0xFF is followed by 0 or RSTn,
                             // so the first FF D9 from here is the real end of the image
        for (size_t k = i + 2 + len; k + 1 < b.size(); ++k)
          if (b[k] == 0xFF && b[k + 1] == 0xD9) {
            h.jpeg_complete = true;
            break;
          }
        return h;
      }
      i += 2 + len;
    }
  }
  return h;
}

std::string hex_prefix(const std::vector<uint8_t>& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < b.size() && i < 8; ++i) {
    if (i) s += ' ';
    s += d[b[i] >> 4];
    s += d[b[i] & 15];
  }
  return s;
}

}  // namespace

RgbImage decode_panorama(const std::vector<uint8_t>& bytes, const std::string& name,
                         const ImageLoadOptions& options) {
  if (bytes.empty()) throw Error(ErrorKind::BadFile, "image '" + name + "' is empty (0 bytes)");
  const Header h = peek_header(bytes);
  if (h.format == Header::Unknown)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is not a JPEG or PNG file (it begins with bytes " +
                                        hex_prefix(bytes) + "); convert it to PNG or JPEG first");
  const char* fmt = h.format == Header::Png ? "PNG" : "JPEG";
  if (!h.size_known)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is a corrupt " + fmt +
                                        " file: no image size in its header (truncated or damaged)");
  // Overflow-free width * height > max_pixels (a PNG header may claim 2^32 - 1 per side).
  if (h.width > 0 && h.height > 0 && (h.width > options.max_pixels || h.height > options.max_pixels / h.width))
    throw Error(ErrorKind::BadFile, "image '" + name + "' is " + std::to_string(h.width) + "x" +
                                        std::to_string(h.height) + ", larger than the " +
                                        std::to_string(options.max_pixels) + "-pixel limit; downscale it first");
  // libjpeg only warns about a truncated file and returns the missing rows grey: refuse it.
  if (h.format == Header::Jpeg && !h.jpeg_complete)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is a truncated JPEG file (no end-of-image marker after its data)");
  cv::Mat raw;
  try {
    raw = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::BadFile, "image '" + name + "' could not be decoded: " + e.what());
  }
  if (raw.empty())
    throw Error(ErrorKind::BadFile, "image '" + name + "' is a corrupt " + std::string(fmt) +
                                        " file: the decoder rejected its data");
  if (raw.cols < 8 || raw.rows < 4)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is " + std::to_string(raw.cols) + "x" +
                                        std::to_string(raw.rows) + ", too small for a panorama");
  if (!options.force_resize && raw.cols != 2 * raw.rows)
    throw Error(ErrorKind::BadFile, "image '" + name + "' is " + std::to_string(raw.cols) + "x" +
                                        std::to_string(raw.rows) +
                                        ", not a 2:1 equirectangular panorama (use --force-resize to stretch it)");
  // Host memory stays at the decoded image plus the result: 16-bit data is scaled in place of
  // the raw image, and the colour conversion writes straight into the returned pixels.
  if (raw.depth() == CV_16U)
    raw.convertTo(raw, CV_8U, 1.0 / 257.0);
  else if (raw.depth() != CV_8U)
    raw.convertTo(raw, CV_8U);
  const int channels = raw.channels();
  if (channels != 1 && channels != 3 && channels != 4)
    throw Error(ErrorKind::BadFile, "image '" + name + "' has " + std::to_string(channels) +
                                        " channels; expected 1, 3 or 4");
  RgbImage out;
  out.width = raw.cols;
  out.height = raw.rows;
  out.rgb.resize(static_cast<size_t>(raw.total()) * 3);
  cv::Mat rgb(raw.rows, raw.cols, CV_8UC3, out.rgb.data());  // a view of out.rgb
  const int code = channels == 1 ? cv::COLOR_GRAY2RGB : channels == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_BGRA2RGB;
  cv::cvtColor(raw, rgb, code);
  if (rgb.data != out.rgb.data())
    throw Error(ErrorKind::Internal, "image '" + name + "': the colour conversion did not write in place");
  return out;
}

RgbImage load_panorama(const std::string& path, const ImageLoadOptions& options) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0)
    throw Error(ErrorKind::BadFile, "cannot open image '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw Error(ErrorKind::BadFile, "image '" + path + "' is not a regular file");
  // No PNG or JPEG within the pixel limit is larger than 8 bytes (16-bit RGBA) per pixel plus
  // compression overhead; refusing bigger files bounds what is read into memory.
  const int64_t max_bytes = options.max_pixels > (INT64_MAX >> 5) ? INT64_MAX
                                                                  : options.max_pixels * 9 + (int64_t(16) << 20);
  if (static_cast<int64_t>(st.st_size) > max_bytes)
    throw Error(ErrorKind::BadFile, "image '" + path + "' is " + std::to_string(st.st_size >> 20) +
                                        " MiB, larger than any image within the " +
                                        std::to_string(options.max_pixels) + "-pixel limit");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorKind::BadFile, "cannot open image '" + path + "'");
  std::vector<uint8_t> bytes(static_cast<size_t>(st.st_size));
  f.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<size_t>(f.gcount()) != bytes.size())
    throw Error(ErrorKind::BadFile, "image '" + path + "': read " + std::to_string(f.gcount()) + " of " +
                                        std::to_string(bytes.size()) + " bytes");
  return decode_panorama(bytes, path, options);
}

RgbImage resize_rgb(const RgbImage& img, int width, int height) {
  if (img.width == width && img.height == height) return img;
  cv::Mat src(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
  cv::Mat dst;
  cv::resize(src, dst, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  RgbImage out;
  out.width = width;
  out.height = height;
  out.rgb.assign(dst.data, dst.data + dst.total() * 3);
  return out;
}

}  // namespace pagc

#include "network/weights/safetensors_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

namespace pagc {

namespace {

void check_shape(const std::string& name, const Shape& shape) {
  for (auto d : shape)
    if (d < 0)
      throw Error(ErrorKind::InvalidArgument,
                  "safetensors writer: tensor '" + printable(name) + "' has negative shape " + shape_string(shape));
}

}  // namespace

bool SafeTensorsWriter::has(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return true;
  return false;
}

void SafeTensorsWriter::add(const std::string& name, const Shape& shape, const std::vector<float>& data,
                            DType dtype) {
  check_shape(name, shape);
  const auto n = static_cast<std::size_t>(shape_numel(shape));
  if (data.size() != n)
    throw Error(ErrorKind::InvalidArgument, "safetensors writer: tensor '" + printable(name) + "' has shape " +
                                                shape_string(shape) + " (" + std::to_string(n) + " elements) but " +
                                                std::to_string(data.size()) + " values");
  std::vector<std::uint8_t> bytes;
  switch (dtype) {
    case DType::F32:
      bytes.resize(n * 4);
      if (n) std::memcpy(bytes.data(), data.data(), n * 4);
      break;
    case DType::F16:
    case DType::BF16:
      bytes.resize(n * 2);
      for (std::size_t i = 0; i < n; ++i) {
        std::uint16_t h;
        if (dtype == DType::F16) {
          h = float_to_half(data[i]);
        } else {  // round to nearest even on the dropped 16 bits; NaN stays NaN
          std::uint32_t b;
          std::memcpy(&b, &data[i], 4);
          if ((b & 0x7fffffffu) > 0x7f800000u) h = static_cast<std::uint16_t>((b >> 16) | 0x40u);
          else h = static_cast<std::uint16_t>((b + 0x7fffu + ((b >> 16) & 1u)) >> 16);
        }
        bytes[2 * i] = static_cast<std::uint8_t>(h & 0xff);
        bytes[2 * i + 1] = static_cast<std::uint8_t>(h >> 8);
      }
      break;
    default:
      throw Error(ErrorKind::InvalidArgument, std::string("safetensors writer: add() writes F32, F16 or BF16, not ") +
                                                  dtype_name(dtype) + " (use add_raw)");
  }
  add_raw(name, dtype, shape, bytes);
}

void SafeTensorsWriter::add_raw(const std::string& name, DType dtype, const Shape& shape,
                                const std::vector<std::uint8_t>& bytes) {
  check_shape(name, shape);
  if (name == "__metadata__")
    throw Error(ErrorKind::InvalidArgument, "safetensors writer: '__metadata__' is not a tensor name");
  if (has(name))
    throw Error(ErrorKind::InvalidArgument, "safetensors writer: tensor '" + printable(name) + "' added twice");
  const auto need = static_cast<std::size_t>(shape_numel(shape)) * dtype_size(dtype);
  if (bytes.size() != need)
    throw Error(ErrorKind::InvalidArgument, "safetensors writer: tensor '" + printable(name) + "' of shape " +
                                                shape_string(shape) + " and dtype " + dtype_name(dtype) + " needs " +
                                                std::to_string(need) + " bytes, got " + std::to_string(bytes.size()));
  entries_.push_back({name, dtype, shape, bytes});
}

void SafeTensorsWriter::add_copy(const SafeTensors& from, const std::string& name) {
  const TensorInfo& t = from.info(name);
  const std::uint8_t* p = from.raw_data(name);
  add_raw(name, t.dtype, t.shape, std::vector<std::uint8_t>(p, p + (t.end - t.begin)));
}

void SafeTensorsWriter::set_metadata(const std::string& key, const std::string& value) {
  metadata_[key] = value;
}

std::vector<std::uint8_t> SafeTensorsWriter::serialize() const {
  nlohmann::json header = nlohmann::json::object();
  if (!metadata_.empty()) header["__metadata__"] = metadata_;
  std::uint64_t offset = 0;
  for (const auto& e : entries_) {
    header[e.name] = {{"dtype", dtype_name(e.dtype)},
                      {"shape", e.shape},
                      {"data_offsets", {offset, offset + e.bytes.size()}}};
    offset += e.bytes.size();
  }
  std::string text;
  try {
    text = header.dump();
  } catch (const nlohmann::json::exception& ex) {  // invalid UTF-8 in a name or value
    throw Error(ErrorKind::InvalidArgument, std::string("safetensors writer: cannot encode header: ") + ex.what());
  }
  while (text.size() % 8) text += ' ';
  std::vector<std::uint8_t> out;
  out.reserve(8 + text.size() + offset);
  const std::uint64_t n = text.size();
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out.insert(out.end(), text.begin(), text.end());
  for (const auto& e : entries_) out.insert(out.end(), e.bytes.begin(), e.bytes.end());
  return out;
}

void SafeTensorsWriter::write(const std::string& path) const {
  const std::vector<std::uint8_t> bytes = serialize();
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const std::string& what, int err) {
    throw Error(ErrorKind::BadFile, "safetensors writer: cannot " + what + " '" + tmp + "': " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail("write", err);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail("flush", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail("close", err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::BadFile, "safetensors writer: cannot rename '" + tmp + "' to '" + path + "': " +
                                        std::strerror(err));
  }
}

}  // namespace pagc

// Image files through OpenCV: decoded to float RGB, encoded in memory and written atomically.
#include "core/io/image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cctype>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/crc32.hpp"

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/exif.hpp"
#include "core/io/file_extension.hpp"
#include "core/io/image_mat.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {
unsigned be16(const unsigned char* p) { return (unsigned(p[0]) << 8) | p[1]; }
unsigned be32(const unsigned char* p) { return (be16(p) << 16) | be16(p + 2); }

std::uint32_t png_crc(const unsigned char* p, size_t n) { return prism3d::crc32(p, n); }

// Walks the chunks of a PNG and checks their CRCs before libpng sees the file: a corrupt or
// truncated PNG then fails with one message naming the byte offset, instead of libpng printing
// its own diagnostics to stderr first.
void check_png_chunks(std::string_view bytes, const fs::path& path) {
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSig, 8) != 0) return;  // not a PNG: OpenCV decides
  const auto* d = reinterpret_cast<const unsigned char*>(bytes.data());
  size_t pos = 8;
  unsigned width = 0, height = 0, bits = 8, channels = 1;
  size_t idat = 0;
  while (true) {
    if (bytes.size() - pos < 12)
      throw Error(path.string() + ": byte offset " + std::to_string(pos) + ": truncated PNG (expected a chunk, " +
                  std::to_string(bytes.size() - pos) + " bytes left)");
    const size_t len = be32(d + pos);
    std::string type(bytes.substr(pos + 4, 4));
    for (char& c : type)
      if (c < 0x20 || c > 0x7e) c = '?';  // a corrupt type must not put control bytes in the message
    if (len > bytes.size() - pos - 12)
      throw Error(path.string() + ": byte offset " + std::to_string(pos) + ": truncated PNG (chunk '" + type +
                  "' needs " + std::to_string(len) + " bytes, " + std::to_string(bytes.size() - pos - 12) + " left)");
    if (png_crc(d + pos + 4, len + 4) != be32(d + pos + 8 + len))
      throw Error(path.string() + ": byte offset " + std::to_string(pos) + ": corrupt PNG (chunk '" + type +
                  "' fails its CRC check)");
    if (type == "IHDR" && len >= 10) {
      width = be32(d + pos + 8);
      height = be32(d + pos + 12);
      bits = d[pos + 16];
      const unsigned colour = d[pos + 17];
      channels = colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 1;
    }
    if (type == "IDAT") idat += len;
    pos += 12 + len;
    if (type == "IEND") break;
  }
  // Deflate packs at most 1032 bytes into one (a 258-byte match in 2 bits), so IDAT chunks of M
  // bytes hold at most ~1032 M bytes of pixels: a small file whose header claims a huge image is
  // corrupt, and is refused before anything is allocated for its pixels.
  const double pixel_bytes = double(width) * double(height) * channels * bits / 8.0;
  if (pixel_bytes > 1032.0 * double(idat) + 4096.0)
    throw Error(path.string() + ": corrupt PNG: its header says " + std::to_string(width) + "x" +
                std::to_string(height) + ", which cannot be compressed into the " + std::to_string(idat) +
                " bytes of its IDAT chunks");
}
}  // namespace

bool is_image_file(const fs::path& path) {
  const std::string e = lowercase_extension(path);
  return e == ".png" || e == ".jpg" || e == ".jpeg";
}

namespace {

bool is_jpeg(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
         static_cast<unsigned char>(bytes[1]) == 0xD8;
}

// libjpeg decodes a truncated file with a warning and grey rows at the bottom; refuse it instead.
// Entropy-coded data never holds FF D9 (an FF in it is followed by 00 or a restart marker), so
// an end-of-image marker after the first start of scan means the scan is complete.
void check_jpeg_end(std::string_view bytes, const fs::path& path) {
  if (!is_jpeg(bytes)) return;
  // The main image's start of scan: walk the marker segments (an EXIF thumbnail inside APP1 has
  // its own scan and end marker).
  const auto* d = reinterpret_cast<const unsigned char*>(bytes.data());
  size_t pos = 2;
  unsigned width = 0, height = 0;
  bool huffman = false;
  while (pos + 4 <= bytes.size()) {
    if (d[pos] != 0xFF) {  // libjpeg skips bytes between segments (with a warning): so does this walk
      ++pos;
      continue;
    }
    const unsigned marker = d[pos + 1];
    if (marker == 0xFF) {
      ++pos;
      continue;
    }
    // FF 00 is no marker (libjpeg skips it as it skips other bytes); TEM, RSTn, SOI have no length.
    if (marker == 0x00 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {
      pos += 2;
      continue;
    }
    if (marker == 0xDA) break;
    // Start of frame (not DHT C4, JPG C8, DAC CC): C0-C3 and C5-C7 are Huffman-coded.
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC &&
        pos + 9 <= bytes.size()) {
      height = be16(d + pos + 5);
      width = be16(d + pos + 7);
      huffman = marker <= 0xC7;
    }
    pos += 2 + be16(d + pos + 2);
  }
  if (pos + 4 > bytes.size() || d[pos + 1] != 0xDA) return;  // no well-formed headers: the decoder names what is wrong
  const size_t eoi = bytes.rfind("\xFF\xD9");
  if (eoi == std::string_view::npos || eoi < pos)
    throw Error(path.string() + ": truncated JPEG: the file ends inside the image data (no end-of-image marker)");
  // Huffman coding spends at least one bit on the DC coefficient of every 8x8 block, so the data
  // after the first start of scan holds at least (blocks / 8) bytes. A small file whose header
  // claims a huge image would otherwise be decoded as a full-size grey image (libjpeg fills what
  // is missing), allocating for pixels it does not have.
  const double min_bytes = std::ceil(width / 8.0) * std::ceil(height / 8.0) / 8.0;
  if (huffman && double(bytes.size() - pos) < min_bytes)
    throw Error(path.string() + ": truncated JPEG: its header says " + std::to_string(width) + "x" +
                std::to_string(height) + ", which needs at least " + std::to_string(size_t(min_bytes)) +
                " bytes of image data, but only " + std::to_string(bytes.size() - pos) + " follow the headers");
}

// EXIF Orientation as OpenCV's own decoder applies it (the test compares the two).
void apply_orientation(cv::Mat& m, int orientation) {
  switch (orientation) {
    case 2: cv::flip(m, m, 1); break;
    case 3: cv::flip(m, m, -1); break;
    case 4: cv::flip(m, m, 0); break;
    case 5: cv::transpose(m, m); break;
    case 6:
      cv::transpose(m, m);
      cv::flip(m, m, 1);
      break;
    case 7:
      cv::transpose(m, m);
      cv::flip(m, m, -1);
      break;
    case 8:
      cv::transpose(m, m);
      cv::flip(m, m, 0);
      break;
    default: break;
  }
}

cv::Mat decode(std::string_view bytes, int flags, const fs::path& path) {
  cv::Mat m;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    m = cv::imdecode(buf, flags);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": cannot decode image (" + e.what() + ")");
  }
  if (m.empty()) throw Error(path.string() + ": cannot decode image (corrupt or unsupported format)");
  return m;
}

// The file decoded as the viewer shows it: JPEGs as 8-bit BGR (grey and CMYK converted by the
// decoder) with their EXIF Orientation applied, other files as stored. `reduced`: 1, 2, 4 or 8.
cv::Mat decode_file(std::string_view bytes, const fs::path& path, int reduced) {
  check_png_chunks(bytes, path);
  // Only PNG and JPEG reach OpenCV: its format sniffing would hand anything else to another
  // decoder (a file with "DICM" at byte 128 goes to GDCM, which asserts and aborts on garbage).
  const bool png = bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
  const bool jpeg = bytes.size() >= 3 && bytes.compare(0, 3, "\xFF\xD8\xFF") == 0;
  if (!png && !jpeg) throw Error(path.string() + ": cannot decode image (corrupt or unsupported format)");
  check_jpeg_end(bytes, path);
  if (!is_jpeg(bytes)) return decode(bytes, cv::IMREAD_UNCHANGED, path);
  int flags = cv::IMREAD_COLOR;
  if (reduced == 2) flags = cv::IMREAD_REDUCED_COLOR_2;
  if (reduced == 4) flags = cv::IMREAD_REDUCED_COLOR_4;
  if (reduced == 8) flags = cv::IMREAD_REDUCED_COLOR_8;
  cv::Mat m = decode(bytes, flags | cv::IMREAD_IGNORE_ORIENTATION, path);
  const ExifInfo exif = read_exif(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  apply_orientation(m, exif.orientation);
  return m;
}

Image to_image(const cv::Mat& m, const fs::path& path) {
  double scale = 1.0;
  switch (m.depth()) {
    case CV_8U: scale = 1.0 / 255.0; break;
    case CV_16U: scale = 1.0 / 65535.0; break;
    case CV_32F: scale = 1.0; break;
    default: throw Error(path.string() + ": unsupported pixel depth (expected 8 or 16 bit)");
  }
  cv::Mat rgb;
  switch (m.channels()) {
    case 1: cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB); break;
    default: throw Error(path.string() + ": unsupported channel count " + std::to_string(m.channels()));
  }
  Image img;
  img.width = rgb.cols;
  img.height = rgb.rows;
  img.data.resize(static_cast<size_t>(img.width) * img.height * 3);
  cv::Mat dst(img.height, img.width, CV_32FC3, img.data.data());
  rgb.convertTo(dst, CV_32F, scale);
  return img;
}

}  // namespace

Image read_image(const fs::path& path) {
  const std::string bytes = read_file_bytes(path);  // names the file when missing
  return to_image(decode_file(bytes, path, 1), path);
}

int reduction_factor(ImageSize size, int min_side) {
  for (int f : {8, 4, 2})
    if (size.width % f == 0 && size.height % f == 0 && std::max(size.width, size.height) / f >= min_side) return f;
  return 1;
}

Image read_image_reduced(const fs::path& path, int factor) {
  if (factor != 1 && factor != 2 && factor != 4 && factor != 8)
    throw Error(path.string() + ": reduced decoding needs a factor of 1, 2, 4 or 8, got " + std::to_string(factor));
  const std::string bytes = read_file_bytes(path);
  const bool jpeg = is_jpeg(bytes);
  cv::Mat m = decode_file(bytes, path, jpeg ? factor : 1);
  if (!jpeg && factor > 1) {
    if (m.cols % factor || m.rows % factor)
      throw Error(path.string() + ": image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                  ", not a multiple of the reduction factor " + std::to_string(factor));
    cv::resize(m, m, cv::Size(m.cols / factor, m.rows / factor), 0, 0, cv::INTER_AREA);
  }
  return to_image(m, path);
}

ImageSize read_image_size(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    throw Error(path.string() + (fs::exists(path, ec) ? ": cannot open image" : ": image not found"));
  }
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof(h));
  const auto got = in.gcount();
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (got >= 24 && std::equal(kPng, kPng + 8, h)) {
    if (std::string(reinterpret_cast<char*>(h + 12), 4) != "IHDR")
      throw Error(path.string() + ": byte offset 12: expected the PNG IHDR chunk");
    const unsigned w = be32(h + 16), hh = be32(h + 20);
    if (w == 0 || hh == 0 || w > (1u << 30) || hh > (1u << 30))
      throw Error(path.string() + ": byte offset 16: invalid PNG size");
    return {int(w), int(hh)};
  }
  if (got >= 2 && h[0] == 0xFF && h[1] == 0xD8) {
    // Walk the JPEG markers to the first start-of-frame.
    in.clear();
    in.seekg(2);
    int orientation = 1;
    for (;;) {
      unsigned char mk[4];
      const auto at = static_cast<long long>(in.tellg());
      if (!in.read(reinterpret_cast<char*>(mk), 4)) break;
      if (mk[0] != 0xFF)
        throw Error(path.string() + ": byte offset " + std::to_string(at) + ": expected a JPEG marker");
      const unsigned marker = mk[1];
      const unsigned len = be16(mk + 2);
      if (marker == 0xFF) {  // fill byte
        in.seekg(at + 1);
        continue;
      }
      if (marker == 0xE1 && len >= 2) {  // EXIF: the Orientation decides which side is the width
        std::vector<unsigned char> seg = {0xFF, 0xD8, 0xFF, 0xE1, mk[2], mk[3]};
        seg.resize(4 + len);
        if (!in.read(reinterpret_cast<char*>(seg.data() + 6), len - 2)) break;
        if (const ExifInfo e = read_exif(seg.data(), seg.size()); e.found) orientation = e.orientation;
      }
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) {
        unsigned char f[5];
        if (!in.read(reinterpret_cast<char*>(f), 5)) break;
        const unsigned hh = be16(f + 1), w = be16(f + 3);
        if (w == 0 || hh == 0)
          throw Error(path.string() + ": byte offset " + std::to_string(at) + ": invalid JPEG size");
        if (orientation_swaps_axes(orientation)) return {int(hh), int(w)};
        return {int(w), int(hh)};
      }
      if (len < 2) throw Error(path.string() + ": byte offset " + std::to_string(at) + ": invalid JPEG segment length");
      in.seekg(at + 2 + len);
    }
    throw Error(path.string() + ": truncated JPEG: no start-of-frame marker found");
  }
  const Image img = read_image(path);
  return {img.width, img.height};
}

cv::Mat to_bgr_mat(const Image& image, int bits) {
  const cv::Mat rgb(image.height, image.width, CV_32FC3, const_cast<float*>(image.data.data()));
  cv::Mat clamped;
  cv::min(cv::max(rgb, 0.0), 1.0, clamped);
  cv::Mat bgr;
  cv::cvtColor(clamped, bgr, cv::COLOR_RGB2BGR);
  cv::Mat out;
  // convertTo rounds to nearest and saturates.
  bgr.convertTo(out, bits == 16 ? CV_16U : CV_8U, bits == 16 ? 65535.0 : 255.0);
  return out;
}

void write_image(const fs::path& path, const Image& image, int bits) {
  const std::string ext = lowercase_extension(path);
  const bool png = ext == ".png";
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";
  if (!png && !jpeg) throw Error(path.string() + ": cannot write image: expected a .png, .jpg or .jpeg name");
  if (bits != 8 && bits != 16) throw Error(path.string() + ": cannot write image: bits must be 8 or 16");
  if (bits == 16 && !png) throw Error(path.string() + ": cannot write image: 16 bits need PNG");
  if (image.width <= 0 || image.height <= 0 || image.data.size() != static_cast<size_t>(image.width) * image.height * 3)
    throw Error(path.string() + ": cannot write image: size does not match its data");
  const cv::Mat out = to_bgr_mat(image, bits);
  std::vector<unsigned char> buf;
  std::vector<int> params;
  if (jpeg) params = {cv::IMWRITE_JPEG_QUALITY, 95};
  bool ok = false;
  try {
    ok = cv::imencode(ext, out, buf, params);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": cannot encode image (" + e.what() + ")");
  }
  if (!ok) throw Error(path.string() + ": cannot encode image");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace prism3d::io

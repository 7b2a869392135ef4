#pragma once
// Builds JPEG files with an EXIF APP1 segment holding chosen tags, in either byte order, for the
// EXIF, orientation and focal-prior tests (known answers, no camera files needed).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace prism3d::test {

struct ExifTags {
  std::optional<int> orientation;
  std::optional<int> focal_35mm;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> focal_mm;           // rational
  std::optional<std::pair<std::uint32_t, std::uint32_t>> focal_plane_x_res;  // rational
  std::optional<int> focal_plane_unit;
  std::optional<std::uint32_t> pixel_x_dimension;  // written as LONG
  std::optional<std::uint32_t> pixel_y_dimension;  // written as SHORT
  std::string make;
  bool big_endian = false;
};

// The TIFF block: header, IFD0 (orientation, make, Exif pointer), Exif IFD, then the values
// that do not fit in an entry.
inline std::vector<unsigned char> exif_tiff(const ExifTags& t) {
  struct Entry {
    unsigned tag, type;
    std::uint32_t count;
    std::vector<unsigned char> value;  // already in byte order
  };
  const bool be = t.big_endian;
  auto u16 = [&](unsigned v) {
    return be ? std::vector<unsigned char>{(unsigned char)(v >> 8), (unsigned char)v}
              : std::vector<unsigned char>{(unsigned char)v, (unsigned char)(v >> 8)};
  };
  auto u32 = [&](std::uint32_t v) {
    std::vector<unsigned char> a = u16(be ? v >> 16 : v & 0xFFFF), b = u16(be ? v & 0xFFFF : v >> 16);
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  auto rational = [&](std::pair<std::uint32_t, std::uint32_t> r) {
    auto a = u32(r.first), b = u32(r.second);
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  std::vector<Entry> ifd0, exif;
  if (t.orientation) ifd0.push_back({0x0112, 3, 1, u16(*t.orientation)});
  if (!t.make.empty()) {
    std::vector<unsigned char> s(t.make.begin(), t.make.end());
    s.push_back(0);
    ifd0.push_back({0x010F, 2, std::uint32_t(s.size()), s});
  }
  if (t.focal_mm) exif.push_back({0x920A, 5, 1, rational(*t.focal_mm)});
  if (t.pixel_x_dimension) exif.push_back({0xA002, 4, 1, u32(*t.pixel_x_dimension)});
  if (t.pixel_y_dimension) exif.push_back({0xA003, 3, 1, u16(*t.pixel_y_dimension)});
  if (t.focal_plane_x_res) exif.push_back({0xA20E, 5, 1, rational(*t.focal_plane_x_res)});
  if (t.focal_plane_unit) exif.push_back({0xA210, 3, 1, u16(*t.focal_plane_unit)});
  if (t.focal_35mm) exif.push_back({0xA405, 3, 1, u16(*t.focal_35mm)});
  const bool has_exif = !exif.empty();
  if (has_exif) ifd0.push_back({0x8769, 4, 1, u32(0)});  // patched below

  std::vector<unsigned char> out = {be ? (unsigned char)'M' : (unsigned char)'I',
                                    be ? (unsigned char)'M' : (unsigned char)'I'};
  auto append = [&](const std::vector<unsigned char>& v) { out.insert(out.end(), v.begin(), v.end()); };
  append(u16(42));
  append(u32(8));
  // Layout: IFD0 at 8, Exif IFD right after it, then the out-of-line values.
  const std::uint32_t ifd0_size = 2 + 12 * std::uint32_t(ifd0.size()) + 4;
  const std::uint32_t exif_at = 8 + ifd0_size;
  const std::uint32_t exif_size = has_exif ? 2 + 12 * std::uint32_t(exif.size()) + 4 : 0;
  std::uint32_t data_at = exif_at + exif_size;
  std::vector<unsigned char> data;
  auto write_ifd = [&](std::vector<Entry>& entries) {
    append(u16(unsigned(entries.size())));
    for (auto& e : entries) {
      if (e.tag == 0x8769) e.value = u32(exif_at);
      append(u16(e.tag));
      append(u16(e.type));
      append(u32(e.count));
      if (e.value.size() <= 4) {
        std::vector<unsigned char> v = e.value;
        v.resize(4, 0);
        append(v);
      } else {
        append(u32(data_at + std::uint32_t(data.size())));
        data.insert(data.end(), e.value.begin(), e.value.end());
      }
    }
    append(u32(0));  // no next IFD
  };
  write_ifd(ifd0);
  if (has_exif) write_ifd(exif);
  append(data);
  return out;
}

// A JPEG of `bgr` (8-bit BGR) with the EXIF segment right after SOI.
inline std::vector<unsigned char> jpeg_with_exif(const cv::Mat& bgr, const ExifTags& tags) {
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  std::vector<unsigned char> app = {'E', 'x', 'i', 'f', 0, 0};
  const auto tiff = exif_tiff(tags);
  app.insert(app.end(), tiff.begin(), tiff.end());
  const size_t len = app.size() + 2;
  std::vector<unsigned char> seg = {0xFF, 0xE1, (unsigned char)(len >> 8), (unsigned char)(len & 0xFF)};
  seg.insert(seg.end(), app.begin(), app.end());
  jpeg.insert(jpeg.begin() + 2, seg.begin(), seg.end());
  return jpeg;
}

}  // namespace prism3d::test

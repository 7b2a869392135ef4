// Minimal EXIF reader: JPEG APP1 "Exif" -> TIFF header -> IFD0 (orientation, make, model, Exif
// IFD pointer) -> Exif IFD (focal tags, pixel dimensions). Every read is bounds-checked.
#include "core/io/exif.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <vector>

namespace prism3d::io {
namespace {

struct Tiff {
  const unsigned char* p;
  std::size_t n;
  bool little;

  bool ok(std::size_t off, std::size_t len) const { return off <= n && len <= n - off; }
  unsigned u16(std::size_t off) const { return little ? p[off] | (p[off + 1] << 8) : (p[off] << 8) | p[off + 1]; }
  std::uint32_t u32(std::size_t off) const {
    const std::uint32_t a = p[off], b = p[off + 1], c = p[off + 2], d = p[off + 3];
    return little ? a | (b << 8) | (c << 16) | (d << 24) : (a << 24) | (b << 16) | (c << 8) | d;
  }

  // One IFD entry: its type, count and where its value starts (inline or at the offset).
  struct Entry {
    unsigned type = 0;
    std::uint32_t count = 0;
    std::size_t value = 0;  // offset of the value bytes in the TIFF data
  };
  static std::size_t type_size(unsigned type) {
    switch (type) {
      case 1:
      case 2:
      case 6:
      case 7: return 1;  // BYTE ASCII SBYTE UNDEFINED
      case 3:
      case 8: return 2;  // SHORT SSHORT
      case 4:
      case 9:
      case 11: return 4;  // LONG SLONG FLOAT
      case 5:
      case 10:
      case 12: return 8;  // RATIONAL SRATIONAL DOUBLE
      default: return 0;
    }
  }
  // The entry for `tag` in the IFD at `ifd` whose value lies inside the data.
  std::optional<Entry> find(std::size_t ifd, unsigned tag) const {
    if (!ok(ifd, 2)) return std::nullopt;
    const unsigned count = u16(ifd);
    for (unsigned i = 0; i < count; ++i) {
      const std::size_t e = ifd + 2 + 12 * std::size_t(i);
      if (!ok(e, 12)) return std::nullopt;
      if (u16(e) != tag) continue;
      Entry out;
      out.type = u16(e + 2);
      out.count = u32(e + 4);
      const std::size_t size = type_size(out.type);
      if (size == 0 || out.count == 0 || out.count > n) return std::nullopt;
      const std::size_t bytes = size * out.count;
      out.value = bytes <= 4 ? e + 8 : u32(e + 8);
      if (!ok(out.value, bytes)) return std::nullopt;
      return out;
    }
    return std::nullopt;
  }
  // The first value of a SHORT or LONG entry.
  std::optional<std::uint32_t> integer(std::size_t ifd, unsigned tag) const {
    const auto e = find(ifd, tag);
    if (!e) return std::nullopt;
    if (e->type == 3) return u16(e->value);
    if (e->type == 4) return u32(e->value);
    return std::nullopt;
  }
  // The first value of a RATIONAL entry, when positive and finite.
  std::optional<double> rational(std::size_t ifd, unsigned tag) const {
    const auto e = find(ifd, tag);
    if (!e || e->type != 5) return std::nullopt;
    const std::uint32_t num = u32(e->value), den = u32(e->value + 4);
    if (num == 0 || den == 0) return std::nullopt;
    return double(num) / double(den);
  }
  std::string ascii(std::size_t ifd, unsigned tag) const {
    const auto e = find(ifd, tag);
    if (!e || e->type != 2) return {};
    std::string s;
    for (std::size_t i = 0; i < e->count && i < 128; ++i) {
      const unsigned char c = p[e->value + i];
      if (c == 0) break;
      s += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  }
};

void read_tiff(const Tiff& t, ExifInfo& info) {
  const std::size_t ifd0 = t.u32(4);
  if (const auto o = t.integer(ifd0, 0x0112); o && *o >= 1 && *o <= 8) info.orientation = int(*o);
  info.make = t.ascii(ifd0, 0x010F);
  info.model = t.ascii(ifd0, 0x0110);
  const auto exif = t.integer(ifd0, 0x8769);
  if (!exif) return;
  const std::size_t ifd = *exif;
  if (const auto f = t.integer(ifd, 0xA405); f && *f > 0) info.focal_35mm = double(*f);
  info.focal_mm = t.rational(ifd, 0x920A);
  info.focal_plane_x_res = t.rational(ifd, 0xA20E);
  if (const auto u = t.integer(ifd, 0xA210)) info.focal_plane_unit = int(*u);
  if (const auto w = t.integer(ifd, 0xA002); w && *w > 0 && *w < (1u << 20)) info.pixel_x_dimension = int(*w);
  if (const auto h = t.integer(ifd, 0xA003); h && *h > 0 && *h < (1u << 20)) info.pixel_y_dimension = int(*h);
}

}  // namespace

std::optional<double> focal_plane_unit_mm(int unit) {
  switch (unit) {
    case 2: return 25.4;
    case 3: return 10.0;
    case 4: return 1.0;
    case 5: return 0.001;
    default: return std::nullopt;
  }
}

ExifInfo read_exif(const unsigned char* data, std::size_t size) {
  ExifInfo info;
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) return info;
  std::size_t pos = 2;
  while (pos + 4 <= size && data[pos] == 0xFF) {
    const unsigned marker = data[pos + 1];
    if (marker == 0xFF) {  // fill byte
      ++pos;
      continue;
    }
    const std::size_t len = (std::size_t(data[pos + 2]) << 8) | data[pos + 3];
    if (marker == 0xDA || marker == 0xD9 || len < 2 || len > size - pos - 2) break;  // no EXIF after the scan
    const unsigned char* seg = data + pos + 4;
    const std::size_t seg_len = len - 2;
    if (marker == 0xE1 && seg_len > 14 && std::equal(seg, seg + 6, "Exif\0\0")) {
      const Tiff t{seg + 6, seg_len - 6, seg[6] == 'I'};
      if ((seg[6] == 'I' || seg[6] == 'M') && seg[7] == seg[6] && t.u16(2) == 42) {
        info.found = true;
        read_tiff(t, info);
      }
      return info;
    }
    pos += 2 + len;
  }
  return info;
}

ExifInfo read_exif_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::vector<unsigned char> buf(1 << 16);
  in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return read_exif(buf.data(), buf.size());
}

}  // namespace prism3d::io

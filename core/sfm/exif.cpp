// Minimal EXIF reader: JPEG APP1 -> TIFF IFD0 -> Exif IFD -> tag 0xA405.
#include "core/sfm/exif.hpp"

#include <algorithm>
#include <fstream>
#include <vector>

namespace prism3d::sfm {
namespace {

struct Tiff {
  const unsigned char* p;
  size_t n;
  bool little;
  bool ok(size_t off, size_t len) const { return off <= n && len <= n - off; }
  unsigned u16(size_t off) const { return little ? p[off] | (p[off + 1] << 8) : (p[off] << 8) | p[off + 1]; }
  unsigned long u32(size_t off) const {
    return little ? (unsigned long)p[off] | ((unsigned long)p[off + 1] << 8) | ((unsigned long)p[off + 2] << 16) |
                        ((unsigned long)p[off + 3] << 24)
                  : ((unsigned long)p[off] << 24) | ((unsigned long)p[off + 1] << 16) |
                        ((unsigned long)p[off + 2] << 8) | (unsigned long)p[off + 3];
  }
  // Value offset of `tag` in the IFD at `ifd`, or 0.
  size_t find(size_t ifd, unsigned tag) const {
    if (!ok(ifd, 2)) return 0;
    const unsigned count = u16(ifd);
    for (unsigned i = 0; i < count; ++i) {
      const size_t e = ifd + 2 + 12 * i;
      if (!ok(e, 12)) return 0;
      if (u16(e) == tag) return e + 8;
    }
    return 0;
  }
};

}  // namespace

std::optional<double> focal_from_exif_bytes(const unsigned char* data, size_t size, int width, int height) {
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) return std::nullopt;
  size_t pos = 2;
  while (pos + 4 <= size && data[pos] == 0xFF) {
    const unsigned marker = data[pos + 1];
    const size_t len = (data[pos + 2] << 8) | data[pos + 3];
    if (marker == 0xDA || len < 2 || pos + 2 + len > size) break;  // start of scan: no EXIF after it
    const unsigned char* seg = data + pos + 4;
    const size_t seg_len = len - 2;
    if (marker == 0xE1 && seg_len > 14 && std::equal(seg, seg + 6, "Exif\0\0")) {
      Tiff t{seg + 6, seg_len - 6, seg[6] == 'I'};
      if (!t.ok(0, 8) || t.u16(2) != 42) return std::nullopt;
      const size_t exif_ptr = t.find(t.u32(4), 0x8769);
      if (!exif_ptr) return std::nullopt;
      const size_t f35 = t.find(t.u32(exif_ptr), 0xA405);
      if (!f35) return std::nullopt;
      const unsigned mm = t.u16(f35);
      if (mm == 0) return std::nullopt;
      return mm / 36.0 * std::max(width, height);
    }
    pos += 2 + len;
  }
  return std::nullopt;
}

std::optional<double> focal_from_exif(const std::filesystem::path& image, int width, int height) {
  std::ifstream in(image, std::ios::binary);
  if (!in) return std::nullopt;
  std::vector<unsigned char> buf(1 << 16);
  in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<size_t>(in.gcount()));
  return focal_from_exif_bytes(buf.data(), buf.size(), width, height);
}

}  // namespace prism3d::sfm

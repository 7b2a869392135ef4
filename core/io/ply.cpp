// 3DGS PLY reader/writer (docs/formats.md#gaussian-ply).
#include "core/io/ply.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "core/io/atomic_file.hpp"
#include "core/io/byte_reader.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

enum class PlyType { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

struct TypeInfo {
  const char* names[2];
  PlyType type;
  size_t size;
};
constexpr TypeInfo kTypes[] = {
    {{"char", "int8"}, PlyType::kI8, 1},      {{"uchar", "uint8"}, PlyType::kU8, 1},
    {{"short", "int16"}, PlyType::kI16, 2},   {{"ushort", "uint16"}, PlyType::kU16, 2},
    {{"int", "int32"}, PlyType::kI32, 4},     {{"uint", "uint32"}, PlyType::kU32, 4},
    {{"float", "float32"}, PlyType::kF32, 4}, {{"double", "float64"}, PlyType::kF64, 8},
};

const TypeInfo* type_by_name(std::string_view n) {
  for (const auto& t : kTypes)
    if (n == t.names[0] || n == t.names[1]) return &t;
  return nullptr;
}

struct Property {
  std::string name;
  const TypeInfo* type = nullptr;
  size_t offset = 0;  // within a binary record
  int target = -1;    // slot in the per-vertex value array, -1 = ignored
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  bool has_list = false;
  size_t stride = 0;
};

// Slots of the values a Gaussian needs.
enum Slot : int { kX = 0, kDc = 3, kOpacity = 6, kScale = 7, kRot = 10, kRest = 14, kNumSlots = 14 + 45 };

int slot_of(const std::string& n) {
  static const char* fixed[] = {"x",       "y",       "z",       "f_dc_0", "f_dc_1", "f_dc_2", "opacity",
                                "scale_0", "scale_1", "scale_2", "rot_0",  "rot_1",  "rot_2",  "rot_3"};
  for (int i = 0; i < 14; ++i)
    if (n == fixed[i]) return i;
  if (n.rfind("f_rest_", 0) == 0) {
    int k = -1;
    if (parse_number(std::string_view(n).substr(7), k) && k >= 0 && k < 45) return kRest + k;
    return -2;  // f_rest beyond degree 3
  }
  return -1;
}

double decode(const char* p, PlyType t) {
  switch (t) {
    case PlyType::kI8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PlyType::kU8: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PlyType::kI16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PlyType::kU16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PlyType::kI32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PlyType::kU32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PlyType::kF32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PlyType::kF64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
  return 0;
}

}  // namespace

PlyGaussians read_gaussian_ply(const fs::path& path) {
  const MappedFile mapped(path);
  const std::string_view bytes = mapped.view();
  const std::string file = path.string();
  // Header: lines up to "end_header\n".
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n")
    throw Error(file + ": byte offset 0: expected the PLY magic 'ply'");
  const size_t end_pos = bytes.find("end_header");
  if (end_pos == std::string::npos) throw Error(file + ": expected 'end_header' in the PLY header");
  size_t body = bytes.find('\n', end_pos);
  if (body == std::string::npos) throw Error(file + ": expected a newline after 'end_header'");
  ++body;
  TextReader hr(bytes.substr(0, body), file);
  std::string_view line;
  hr.next_line(line);  // "ply"
  bool binary = false, have_format = false;
  std::vector<Element> elements;
  while (hr.next_line(line)) {
    const auto tok = split_ws(line);
    if (tok.empty()) continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) hr.fail("expected 'format binary_little_endian|ascii 1.0'");
      if (tok[1] == "binary_little_endian")
        binary = true;
      else if (tok[1] == "ascii")
        binary = false;
      else
        hr.fail("unsupported PLY format '" + std::string(tok[1]) + "' (expected binary_little_endian or ascii)");
      have_format = true;
    } else if (tok[0] == "element") {
      if (tok.size() != 3) hr.fail("expected 'element NAME COUNT'");
      Element e;
      e.name = std::string(tok[1]);
      e.count = parse_token<std::uint64_t>(hr, tok[2], "element count");
      elements.push_back(std::move(e));
    } else if (tok[0] == "property") {
      if (elements.empty()) hr.fail("property before any element");
      Element& e = elements.back();
      if (tok.size() >= 2 && tok[1] == "list") {
        e.has_list = true;
        continue;
      }
      if (tok.size() != 3) hr.fail("expected 'property TYPE NAME'");
      Property p;
      p.type = type_by_name(tok[1]);
      if (!p.type) hr.fail("unknown property type '" + std::string(tok[1]) + "'");
      p.name = std::string(tok[2]);
      p.offset = e.stride;
      e.stride += p.type->size;
      for (const auto& q : e.props)
        if (q.name == p.name) hr.fail("duplicate property '" + p.name + "'");
      e.props.push_back(std::move(p));
    } else {
      hr.fail("unexpected header line '" + std::string(line) + "'");
    }
  }
  if (!have_format) throw Error(file + ": expected a 'format' line in the PLY header");
  size_t vi = 0;
  while (vi < elements.size() && elements[vi].name != "vertex") ++vi;
  if (vi == elements.size()) throw Error(file + ": expected an 'element vertex' in the PLY header");
  Element& v = elements[vi];
  if (v.has_list) throw Error(file + ": the vertex element has list properties, which a 3DGS PLY has not");
  bool seen[kNumSlots] = {};
  int n_rest = 0;
  for (auto& p : v.props) {
    const int s = slot_of(p.name);
    if (s == -2) throw Error(file + ": property '" + p.name + "': more than 45 f_rest coefficients");
    if (s >= 0) {
      p.target = s;
      seen[s] = true;
      if (s >= kRest) ++n_rest;
    }
  }
  for (int s = 0; s < kRest; ++s)
    if (!seen[s]) {
      static const char* names[] = {"x",       "y",       "z",       "f_dc_0", "f_dc_1", "f_dc_2", "opacity",
                                    "scale_0", "scale_1", "scale_2", "rot_0",  "rot_1",  "rot_2",  "rot_3"};
      throw Error(file + ": missing vertex property '" + names[s] + "' (not a 3DGS PLY?)");
    }
  int degree = -1;
  for (int d = 0; d <= 3; ++d)
    if (n_rest == 3 * ((d + 1) * (d + 1) - 1)) degree = d;
  if (degree < 0) throw Error(file + ": " + std::to_string(n_rest) + " f_rest properties (expected 0, 9, 24 or 45)");
  const int per_channel = (degree + 1) * (degree + 1) - 1;
  for (int k = 0; k < n_rest; ++k)
    if (!seen[kRest + k]) throw Error(file + ": missing property f_rest_" + std::to_string(k));

  // Elements before the vertex must be skippable.
  size_t skip = 0;
  for (size_t i = 0; i < vi; ++i) {
    if (elements[i].has_list || !binary)
      throw Error(file + ": element '" + elements[i].name + "' before 'vertex' cannot be skipped");
    skip += elements[i].count * elements[i].stride;
  }

  const std::uint64_t n = v.count;
  PlyGaussians out;
  std::vector<double> vals(kNumSlots, 0.0);
  auto store = [&](std::uint64_t i) {
    for (int s = 0; s < kNumSlots; ++s)
      if (!std::isfinite(vals[s]))
        throw Error(file + ": vertex " + std::to_string(i) + ": non-finite value in a 3DGS property");
    auto& g = out.gaussians;
    for (int k = 0; k < 3; ++k) g.means[i * 3 + k] = float(vals[kX + k]);
    for (int k = 0; k < 3; ++k) g.sh0[i * 3 + k] = float(vals[kDc + k]);
    g.opacity_logits[i] = float(vals[kOpacity]);
    for (int k = 0; k < 3; ++k) g.log_scales[i * 3 + k] = float(vals[kScale + k]);
    for (int k = 0; k < 4; ++k) g.quats[i * 4 + k] = float(vals[kRot + k]);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < per_channel; ++k)
        g.sh_rest[(i * render::kShRestCoeffs + k) * 3 + c] = float(vals[kRest + c * per_channel + k]);
  };

  if (binary) {
    const size_t avail = bytes.size() - body;
    if (v.stride == 0 || skip > avail || n > (avail - skip) / v.stride)
      throw Error(file + ": byte offset " + std::to_string(body) + ": header declares " + std::to_string(n) +
                  " vertices of " + std::to_string(v.stride) + " bytes, but the file has only " +
                  std::to_string(avail) + " bytes of data");
    out.gaussians.resize(n);
    out.gaussians.set_zero();
    const char* base = bytes.data() + body + skip;
    for (std::uint64_t i = 0; i < n; ++i) {
      const char* rec = base + i * v.stride;
      for (const auto& p : v.props)
        if (p.target >= 0) vals[p.target] = decode(rec + p.offset, p.type->type);
      store(i);
    }
  } else {
    TextReader r(bytes.substr(body), file);
    // Line numbers continue after the header.
    std::string_view l;
    const size_t header_lines = hr.line_number();
    // Each vertex needs at least 2 bytes per property ("0 "): bounds the count before allocating.
    if (n > bytes.size() / (2 * v.props.size()))
      throw Error(file + ": header declares " + std::to_string(n) + " vertices, more than the file can hold");
    out.gaussians.resize(n);
    out.gaussians.set_zero();
    for (std::uint64_t i = 0; i < n; ++i) {
      if (!r.next_data_line(l))
        throw Error(file + ": unexpected end of file: expected " + std::to_string(n) + " vertices, got " +
                    std::to_string(i));
      const auto tok = split_ws(l);
      const std::string where =
          file + ":" + std::to_string(header_lines + r.line_number()) + ": vertex " + std::to_string(i);
      if (tok.size() != v.props.size())
        throw Error(where + ": expected " + std::to_string(v.props.size()) + " values, got " +
                    std::to_string(tok.size()));
      for (size_t k = 0; k < tok.size(); ++k) {
        if (v.props[k].target < 0) continue;
        double d = 0;
        std::string_view t = tok[k];
        if (!t.empty() && t.front() == '+') t.remove_prefix(1);
        auto res = std::from_chars(t.data(), t.data() + t.size(), d);
        if (res.ec != std::errc() || res.ptr != t.data() + t.size())
          throw Error(where + ": expected a number for '" + v.props[k].name + "', got '" + std::string(tok[k]) + "'");
        vals[v.props[k].target] = d;
      }
      store(i);
    }
  }
  out.sh_degree = degree;
  return out;
}

void write_gaussian_ply(const fs::path& path, const render::Gaussians& g) {
  const size_t n = g.size();
  if (g.means.size() != n * 3 || g.quats.size() != n * 4 || g.log_scales.size() != n * 3 || g.sh0.size() != n * 3 ||
      g.sh_rest.size() != n * render::kShRestCoeffs * 3)
    throw Error(path.string() + ": cannot write PLY: Gaussian arrays have inconsistent sizes");
  std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) + "\n";
  std::vector<std::string> names = {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"};
  for (int k = 0; k < 45; ++k) names.push_back("f_rest_" + std::to_string(k));
  for (const char* s : {"opacity", "scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
    names.push_back(s);
  for (const auto& s : names) header += "property float " + s + "\n";
  header += "end_header\n";
  constexpr size_t kFloats = 62;
  std::string out;
  out.reserve(header.size() + n * kFloats * 4);
  out += header;
  std::vector<float> rec(kFloats);
  for (size_t i = 0; i < n; ++i) {
    size_t j = 0;
    for (int k = 0; k < 3; ++k) rec[j++] = g.means[i * 3 + k];
    for (int k = 0; k < 3; ++k) rec[j++] = 0.0f;
    for (int k = 0; k < 3; ++k) rec[j++] = g.sh0[i * 3 + k];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < render::kShRestCoeffs; ++k) rec[j++] = g.sh_rest[(i * render::kShRestCoeffs + k) * 3 + c];
    rec[j++] = g.opacity_logits[i];
    for (int k = 0; k < 3; ++k) rec[j++] = g.log_scales[i * 3 + k];
    for (int k = 0; k < 4; ++k) rec[j++] = g.quats[i * 4 + k];
    out.append(reinterpret_cast<const char*>(rec.data()), kFloats * 4);
  }
  write_file_atomic(path, out);
}

}  // namespace prism3d::io

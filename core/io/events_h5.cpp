// DSEC-like events.h5 through the HDF5 C API: events/{t,x,y,p}, optional t_offset, and
// width/height attributes on the events group.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/child_process.hpp"
#include "core/io/events.hpp"
#include "core/io/events_h5.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

// Owns one HDF5 identifier.
class H5Id {
 public:
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Id() {
    if (id_ >= 0) close_(id_);
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void silence_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

struct DatasetInfo {
  std::uint64_t n = 0;
  H5T_class_t cls = H5T_NO_CLASS;
  size_t type_size = 0;
  bool is_signed = false;
};

DatasetInfo inspect(hid_t ds, const std::string& where, bool scalar_ok) {
  DatasetInfo info;
  H5Id space(H5Dget_space(ds), H5Sclose);
  H5Id type(H5Dget_type(ds), H5Tclose);
  if (!space.ok() || !type.ok()) throw Error(where + ": cannot read the dataset's shape or type");
  const int nd = H5Sget_simple_extent_ndims(space.get());
  if (nd == 0 && scalar_ok) {
    info.n = 1;
  } else if (nd == 1) {
    hsize_t dim = 0;
    H5Sget_simple_extent_dims(space.get(), &dim, nullptr);
    info.n = dim;
  } else {
    throw Error(where + ": expected a one-dimensional dataset, got " + std::to_string(nd) + " dimensions");
  }
  info.cls = H5Tget_class(type.get());
  info.type_size = H5Tget_size(type.get());
  if (info.cls != H5T_INTEGER) throw Error(where + ": expected an integer dataset");
  if (info.type_size == 0 || info.type_size > 16)
    throw Error(where + ": integer type of " + std::to_string(info.type_size) + " bytes (corrupt file?)");
  info.is_signed = H5Tget_sign(type.get()) == H5T_SGN_2;
  // The elements must fit in the bytes the file holds, whatever the layout, so that a corrupt
  // header cannot make us allocate far more than the file has: contiguous and compact data are
  // stored as they are, chunked data at most 1032x deflated (deflate's largest ratio).
  if (info.n > 0) {
    H5Id plist(H5Dget_create_plist(ds), H5Pclose);
    const H5D_layout_t layout = plist.ok() ? H5Pget_layout(plist.get()) : H5D_LAYOUT_ERROR;
    H5Id fid(H5Iget_file_id(ds), H5Fclose);
    hsize_t file_bytes = 0;
    if (fid.ok()) H5Fget_filesize(fid.get(), &file_bytes);
    const hsize_t stored = std::min<hsize_t>(H5Dget_storage_size(ds), file_bytes);
    const double ratio = layout == H5D_CHUNKED ? 1032.0 : 1.0;
    if (double(info.n) * double(info.type_size) > ratio * double(stored) + (layout == H5D_CHUNKED ? 4096.0 : 0.0))
      throw Error(where + ": dataset claims " + std::to_string(info.n) + " elements but stores only " +
                  std::to_string(stored) + " bytes");
  }
  return info;
}

template <class T>
std::vector<T> read_dataset(hid_t group, const char* name, hid_t mem_type, const std::string& file,
                            DatasetInfo* info_out = nullptr) {
  const std::string where = file + ": dataset events/" + name;
  if (H5Lexists(group, name, H5P_DEFAULT) <= 0) throw Error(where + " not found");
  H5Id ds(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Error(where + ": cannot open");
  const DatasetInfo info = inspect(ds.get(), where, false);
  if (info_out) *info_out = info;
  std::vector<T> out(info.n);
  if (info.n > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Error(where + ": read failed (corrupt file?)");
  return out;
}

std::optional<std::int64_t> read_scalar_i64(hid_t loc, const char* name, const std::string& where) {
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return std::nullopt;
  H5Id ds(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) throw Error(where + ": cannot open");
  const DatasetInfo info = inspect(ds.get(), where, true);
  if (info.n != 1) throw Error(where + ": expected a single value");
  std::int64_t v = 0;
  if (H5Dread(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0) throw Error(where + ": read failed");
  return v;
}

int read_int_attr(hid_t obj, const char* name, const std::string& where) {
  if (H5Aexists(obj, name) <= 0) return 0;
  H5Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  std::int64_t v = 0;
  if (!a.ok() || H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0)
    throw Error(where + ": cannot read attribute '" + name + "' as an integer");
  if (v < 0 || v > 65536)
    throw Error(where + ": attribute '" + std::string(name) + "' = " + std::to_string(v) + " is not a sensor size");
  return static_cast<int>(v);
}

std::vector<std::uint16_t> read_coords(hid_t group, const char* name, const std::string& file) {
  // Read wide and check the range, so that no value is silently clipped by HDF5's conversion.
  const auto wide = read_dataset<std::int64_t>(group, name, H5T_NATIVE_INT64, file);
  std::vector<std::uint16_t> out(wide.size());
  for (size_t i = 0; i < wide.size(); ++i) {
    if (wide[i] < 0 || wide[i] > 65535)
      throw Error(file + ": event " + std::to_string(i) + ": " + name + " = " + std::to_string(wide[i]) +
                  " is not a pixel coordinate");
    out[i] = static_cast<std::uint16_t>(wide[i]);
  }
  return out;
}

// The child's answer to read_events_h5: width, height, count, then t, x, y and p as stored in
// memory (parent and child are the same binary).
template <class T>
void put_bytes(std::string& out, const T* data, size_t n) {
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
}

template <class T>
void take_bytes(const std::string& in, size_t& pos, T* data, size_t n) {
  if (in.size() - pos < n * sizeof(T)) throw Error("events.h5 reader: short answer from its child process");
  if (n > 0) std::memcpy(data, in.data() + pos, n * sizeof(T));
  pos += n * sizeof(T);
}

std::string serialize(const EventStream& ev) {
  std::string out;
  const std::int64_t head[3] = {ev.width, ev.height, static_cast<std::int64_t>(ev.size())};
  put_bytes(out, head, 3);
  put_bytes(out, ev.t.data(), ev.size());
  put_bytes(out, ev.x.data(), ev.size());
  put_bytes(out, ev.y.data(), ev.size());
  put_bytes(out, ev.p.data(), ev.size());
  return out;
}

EventStream deserialize(const std::string& in) {
  size_t pos = 0;
  std::int64_t head[3] = {};
  take_bytes(in, pos, head, 3);
  const auto n = static_cast<size_t>(head[2]);
  constexpr size_t kBytesPerEvent = sizeof(double) + 2 * sizeof(std::uint16_t) + sizeof(std::int8_t);
  if (head[2] < 0 || (in.size() - pos) / kBytesPerEvent < n)
    throw Error("events.h5 reader: short answer from its child process");
  EventStream ev;
  ev.width = static_cast<int>(head[0]);
  ev.height = static_cast<int>(head[1]);
  ev.t.resize(n);
  ev.x.resize(n);
  ev.y.resize(n);
  ev.p.resize(n);
  take_bytes(in, pos, ev.t.data(), n);
  take_bytes(in, pos, ev.x.data(), n);
  take_bytes(in, pos, ev.y.data(), n);
  take_bytes(in, pos, ev.p.data(), n);
  return ev;
}

}  // namespace

EventStream read_events_h5(const fs::path& path) {
  // The budget is far above what a real file needs (its events at 16x compression, twice over:
  // HDF5's buffers and the answer) and stops libhdf5's runaway reads
  // (docs/reliability.md#round-three-the-hdf5-reader-past-106).
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  const std::size_t bytes = ec ? 0 : std::size_t(size);
  ChildLimits limits;
  limits.memory_bytes = (std::size_t(512) << 20) + 64 * bytes;
  limits.cpu_seconds = 30 + int(std::min<std::size_t>(bytes >> 22, 1 << 20));  // + 1 s per 4 MiB
  return deserialize(run_in_child([&] { return serialize(read_events_h5_in_process(path)); }, path.string(), limits));
}

EventStream read_events_h5_in_process(const fs::path& path) {
  silence_hdf5();
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(file + ": file not found");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(file + ": not an HDF5 file (bad signature)");
  H5Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.ok()) throw Error(file + ": cannot open HDF5 file");
  if (H5Lexists(f.get(), "events", H5P_DEFAULT) <= 0) throw Error(file + ": expected a group 'events'");
  H5Id g(H5Gopen2(f.get(), "events", H5P_DEFAULT), H5Gclose);
  if (!g.ok()) throw Error(file + ": cannot open group 'events'");

  EventStream ev;
  ev.width = read_int_attr(g.get(), "width", file + ": group events");
  ev.height = read_int_attr(g.get(), "height", file + ": group events");
  DatasetInfo tinfo;
  const auto t_us = read_dataset<std::int64_t>(g.get(), "t", H5T_NATIVE_INT64, file, &tinfo);
  if (tinfo.type_size > 8 || (!tinfo.is_signed && tinfo.type_size == 8))
    throw Error(file + ": dataset events/t: expected int64 or uint32 microseconds");
  ev.x = read_coords(g.get(), "x", file);
  ev.y = read_coords(g.get(), "y", file);
  DatasetInfo pinfo;
  const auto p = read_dataset<std::int64_t>(g.get(), "p", H5T_NATIVE_INT64, file, &pinfo);
  const size_t n = t_us.size();
  if (ev.x.size() != n || ev.y.size() != n || p.size() != n)
    throw Error(file + ": events/t, x, y and p differ in length (" + std::to_string(n) + ", " +
                std::to_string(ev.x.size()) + ", " + std::to_string(ev.y.size()) + ", " + std::to_string(p.size()) +
                ")");
  std::int64_t offset = 0;
  if (auto o = read_scalar_i64(f.get(), "t_offset", file + ": dataset t_offset"))
    offset = *o;
  else if (auto o2 = read_scalar_i64(g.get(), "t_offset", file + ": dataset events/t_offset"))
    offset = *o2;

  ev.t.resize(n);
  ev.p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    // Division (not * 1e-6) gives the double nearest to the decimal value in seconds.
    std::int64_t us = 0;
    if (__builtin_add_overflow(t_us[i], offset, &us))  // signed overflow would be UB
      throw Error(file + ": event " + std::to_string(i) + ": time " + std::to_string(t_us[i]) + " + t_offset " +
                  std::to_string(offset) + " overflows int64 microseconds");
    ev.t[i] = static_cast<double>(us) / 1e6;
    if (p[i] == 1)
      ev.p[i] = 1;
    else if (p[i] == 0 || p[i] == -1)
      ev.p[i] = -1;
    else
      throw Error(file + ": event " + std::to_string(i) + ": polarity " + std::to_string(p[i]) +
                  " (expected 0/1 or -1/+1)");
  }
  validate_events(ev, file);
  return ev;
}

void write_events_h5(const fs::path& path, const EventStream& ev) {
  silence_hdf5();
  validate_events(ev, path.string());
  const std::string file = path.string();
  const size_t n = ev.size();
  std::vector<std::int64_t> t(n);
  std::vector<std::uint8_t> p(n);
  for (size_t i = 0; i < n; ++i) {
    const double us = std::round(ev.t[i] * 1e6);
    if (std::abs(us) > 9.0e18) throw Error(file + ": cannot write event " + std::to_string(i) + ": time out of range");
    t[i] = static_cast<std::int64_t>(us);
    p[i] = ev.p[i] > 0 ? 1 : 0;
  }
  write_file_atomic_via(path, [&](const fs::path& temp) {
    H5Id f(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!f.ok()) throw Error(file + ": cannot create HDF5 file " + temp.string());
    H5Id g(H5Gcreate2(f.get(), "events", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.ok()) throw Error(file + ": cannot create group 'events'");
    const hsize_t dim = n;
    auto put = [&](const char* name, hid_t file_type, hid_t mem_type, const void* data) {
      H5Id space(H5Screate_simple(1, &dim, nullptr), H5Sclose);
      H5Id ds(H5Dcreate2(g.get(), name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (!ds.ok() || (n > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        throw Error(file + ": cannot write dataset events/" + name);
    };
    put("t", H5T_STD_I64LE, H5T_NATIVE_INT64, t.data());
    put("x", H5T_STD_U16LE, H5T_NATIVE_UINT16, ev.x.data());
    put("y", H5T_STD_U16LE, H5T_NATIVE_UINT16, ev.y.data());
    put("p", H5T_STD_U8LE, H5T_NATIVE_UINT8, p.data());
    for (auto [name, value] : {std::pair{"width", ev.width}, std::pair{"height", ev.height}}) {
      if (value <= 0) continue;
      H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
      H5Id a(H5Acreate2(g.get(), name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      const std::int32_t v = value;
      if (!a.ok() || H5Awrite(a.get(), H5T_NATIVE_INT32, &v) < 0)
        throw Error(file + ": cannot write attribute events/" + name);
    }
    if (H5Fflush(f.get(), H5F_SCOPE_GLOBAL) < 0) throw Error(file + ": HDF5 flush failed");
  });
}

}  // namespace prism3d::io

#pragma once
// checkpoint.p3d: a versioned container of named arrays (float32, float64, int64, uint8/bytes)
// with a CRC-32 per entry, written atomically. Readers check the magic, version, every size
// against the file length, every CRC, and reject NaN/Inf in float arrays, naming the entry.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/render/gaussians.hpp"

namespace prism3d::train {

inline constexpr std::uint32_t kCheckpointVersion = 1;

struct CheckpointArchive {
  std::map<std::string, std::vector<float>> f32;
  std::map<std::string, std::vector<double>> f64;
  std::map<std::string, std::vector<std::int64_t>> i64;
  std::map<std::string, std::string> bytes;  // text blobs: config JSON, RNG state

  const std::vector<float>& get_f32(const std::string& key) const;
  const std::vector<double>& get_f64(const std::string& key) const;
  const std::vector<std::int64_t>& get_i64(const std::string& key) const;
  const std::string& get_bytes(const std::string& key) const;
};

void write_checkpoint(const std::filesystem::path& path, const CheckpointArchive& archive);
CheckpointArchive read_checkpoint(const std::filesystem::path& path);

// The Gaussians of a trainer's checkpoint (entries gaussians/<array>); a wrong-sized entry is a
// prism3d::Error naming `path` and the entry.
render::Gaussians checkpoint_gaussians(const CheckpointArchive& archive, const std::filesystem::path& path);

std::uint32_t crc32(const void* data, std::size_t size);

}  // namespace prism3d::train

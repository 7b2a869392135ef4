// Atomic writes: content lands complete, no temporary is left, and a failed write keeps the old
// file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include "core/io/atomic_file.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
namespace fs = std::filesystem;
using test::ScratchDir;

size_t count_entries(const fs::path& d) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

TEST(AtomicFile, WritesAndReplacesWithoutLeftovers) {
  ScratchDir dir;
  write_file_atomic(dir / "a.txt", "first");
  EXPECT_EQ(test::read_text(dir / "a.txt"), "first");
  write_file_atomic(dir / "a.txt", [](std::ostream& o) { o << "second " << 2; });
  EXPECT_EQ(test::read_text(dir / "a.txt"), "second 2");
  write_file_atomic(dir / "a.txt", std::string_view());
  EXPECT_EQ(test::read_text(dir / "a.txt"), "");
  EXPECT_EQ(count_entries(dir.path()), 1u);
  write_file_atomic(dir / "sub" / "dir" / "b.bin", std::string("\0\1\2", 3));
  EXPECT_EQ(fs::file_size(dir / "sub" / "dir" / "b.bin"), 3u);
}

TEST(AtomicFile, FailingWriterKeepsTheOldFile) {
  ScratchDir dir;
  write_file_atomic(dir / "a.txt", "old");
  EXPECT_THROW(write_file_atomic(dir / "a.txt",
                                 [](std::ostream& o) {
                                   o << "partial";
                                   throw Error("writer failed");
                                 }),
               Error);
  EXPECT_EQ(test::read_text(dir / "a.txt"), "old");
  EXPECT_THROW(write_file_atomic_via(dir / "a.txt",
                                     [](const fs::path& tmp) {
                                       test::write_text(tmp, "partial");
                                       throw Error("library failed");
                                     }),
               Error);
  EXPECT_EQ(test::read_text(dir / "a.txt"), "old");
  EXPECT_EQ(count_entries(dir.path()), 1u);
}

TEST(AtomicFile, UnwritableDirectoryIsAnErrorNamingThePath) {
  ScratchDir dir;
  // A parent that is a regular file cannot hold files, for root too.
  test::write_text(dir / "plain", "x");
  test::expect_error([&] { write_file_atomic(dir / "plain" / "a.txt", "data"); }, {"plain/a.txt", "cannot"});
  // The target itself is a directory: rename fails, the temporary is removed.
  fs::create_directories(dir / "isdir" / "child");
  test::expect_error([&] { write_file_atomic(dir / "isdir", "data"); }, {"isdir", "rename"});
  EXPECT_EQ(count_entries(dir.path()), 2u);
}

// Root ignores permission bits: as root the write runs in a child that dropped to uid/gid 65534
// (the owner of the folder then), so the folder really is read-only for the writer.
TEST(AtomicFile, ReadOnlyDirectoryKeepsTheOldFile) {
  ScratchDir dir;
  fs::create_directories(dir / "ro");
  write_file_atomic(dir / "ro" / "a.txt", "old");
  const bool root = ::geteuid() == 0;
  if (root) ASSERT_EQ(::chown((dir / "ro").c_str(), 65534, 65534), 0);
  ::chmod((dir / "ro").c_str(), 0555);
  const pid_t child = ::fork();
  if (child == 0) {
    if (root && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
    try {
      write_file_atomic(dir / "ro" / "a.txt", "new");
    } catch (const Error& e) {
      const std::string m = e.what();
      ::_exit(m.find("ro/a.txt") != std::string::npos && m.find("temporary") != std::string::npos ? 0 : 2);
    }
    ::_exit(1);  // the write succeeded
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ::chmod((dir / "ro").c_str(), 0755);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the write succeeded, 2: the error did not name the file, 3: setuid failed";
  EXPECT_EQ(test::read_text(dir / "ro" / "a.txt"), "old");
  std::printf("[ read-only ] %s\n", root ? "as uid 65534 (the test runs as root)" : "as this user");
}

TEST(AtomicFile, WriterThatProducesNoFileIsAnError) {
  ScratchDir dir;
  write_file_atomic(dir / "a.txt", "old");
  EXPECT_THROW(write_file_atomic_via(dir / "a.txt", [](const fs::path&) {}), Error);  // no file produced
  EXPECT_EQ(test::read_text(dir / "a.txt"), "old");
}

// A writer killed mid-write leaves ".NAME.tmp.PID.N"; only those of processes that no longer
// exist are removed, anywhere under the folder, and nothing else is touched.
TEST(AtomicFile, StaleTemporariesOfDeadWritersAreRemoved) {
  ScratchDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // reaped: the PID names no process now
  const std::string dead = std::to_string(child), live = std::to_string(::getpid());
  fs::create_directories(dir / "sparse");
  const std::vector<fs::path> stale = {dir / (".checkpoint.p3d.tmp." + dead + ".0"),
                                       dir / "sparse" / (".images.bin.tmp." + dead + ".7")};
  const std::vector<fs::path> kept = {dir / (".log.csv.tmp." + live + ".3"),  // a live writer
                                      dir / "checkpoint.p3d",
                                      dir / (".notes.tmp." + dead),         // no counter
                                      dir / (".x.tmp.12a.0"),               // not a PID
                                      dir / ("plain.tmp." + dead + ".0")};  // not hidden
  for (const auto& p : stale) write_file_atomic(p, "torn");
  for (const auto& p : kept) write_file_atomic(p, "keep");
  EXPECT_EQ(remove_stale_temp_files(dir.path()), 2);
  for (const auto& p : stale) EXPECT_FALSE(fs::exists(p)) << p;
  for (const auto& p : kept) EXPECT_TRUE(fs::exists(p)) << p;
  EXPECT_EQ(remove_stale_temp_files(dir / "no-such-folder"), 0);
}

}  // namespace
}  // namespace prism3d::io

// run_in_child: bytes, errors and crashes of the child come back to the parent; the events.h5
// reader survives the files that crash libhdf5 1.10 (found by fuzz_events_h5).
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/io/child_process.hpp"
#include "core/io/events.hpp"
#include "core/io/events_h5.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

TEST(ChildProcess, ReturnsTheChildsBytesThroughMoreThanOnePipeBuffer) {
  std::string big(300000, '\0');
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7 + 3);
  EXPECT_EQ(run_in_child([&] { return big; }, "work"), big);
  EXPECT_EQ(run_in_child([] { return std::string(); }, "work"), "");
}

TEST(ChildProcess, AnErrorInTheChildIsRethrownWithItsMessage) {
  test::expect_error([] { run_in_child([]() -> std::string { throw Error("f.h5: bad group"); }, "f.h5"); },
                     {"f.h5: bad group"});
}

TEST(ChildProcess, ACrashInTheChildIsAnErrorNamingTheFile) {
  test::expect_error(
      [] {
        run_in_child(
            []() -> std::string {
              std::signal(SIGSEGV, SIG_DFL);  // not a sanitizer's handler: die as a release build would
              std::raise(SIGSEGV);
              return "unreachable";
            },
            "dir/events.h5");
      },
      {"dir/events.h5", "corrupt file", "crashed"});
}

TEST(ChildProcess, TheChildsMemoryIsItsOwn) {
  int value = 1;
  run_in_child(
      [&] {
        value = 2;
        return std::string();
      },
      "work");
  EXPECT_EQ(value, 1);  // it ran in another process, not here
}

TEST(ChildProcess, AChildThatAllocatesWithoutEndStopsAtItsMemoryBudget) {
  if (!child_memory_limit_supported()) GTEST_SKIP() << "sanitizer build: no address-space limit";
  ChildLimits limits;
  limits.memory_bytes = std::size_t(256) << 20;
  test::expect_error(
      [&] {
        run_in_child(
            []() -> std::string {
              std::vector<std::unique_ptr<char[]>> blocks;
              for (int i = 0; i < 4096; ++i) {  // 64 GiB, more than the machine has
                blocks.emplace_back(new char[16 << 20]);
                std::memset(blocks.back().get(), 1, 16 << 20);
              }
              return "unreachable";
            },
            "dir/events.h5", limits);
      },
      {"dir/events.h5", "corrupt file", "256 MiB"});
  // The limit is the child's: this process allocates as before.
  std::vector<char> here(std::size_t(300) << 20, 1);
  EXPECT_EQ(here.back(), 1);
}

TEST(ChildProcess, AChildThatNeverEndsStopsAtItsCpuBudget) {
  ChildLimits limits;
  limits.cpu_seconds = 1;
  test::expect_error(
      [&] {
        run_in_child(
            []() -> std::string {
              volatile unsigned long spin = 0;
              while (true) spin = spin + 1;
            },
            "dir/events.h5", limits);
      },
      {"dir/events.h5", "corrupt file", "1 s of CPU time"});
}

TEST(EventsH5, AFileOnWhichLibhdf5AllocatesWithoutEndIsAnError) {
  // libhdf5 1.10.8 grows by about 150 MB/s on this 5 kB file (found by fuzz_events_h5) until the
  // machine runs out; the child's memory budget ends it.
  if (!child_memory_limit_supported()) GTEST_SKIP() << "sanitizer build: no address-space limit";
  const auto path = std::filesystem::path(PRISM3D_TESTS_DIR) / "fuzz/regressions/events_h5_libhdf5_runaway.h5";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  test::expect_error([&] { read_events(path); }, {"events_h5_libhdf5_runaway.h5"});
}

TEST(EventsH5, FilesThatCrashLibhdf5AreErrorsNamingTheFile) {
  for (const char* name : {"events_h5_libhdf5_segv_1.h5", "events_h5_libhdf5_segv_2.h5"}) {
    const auto path = std::filesystem::path(PRISM3D_TESTS_DIR) / "fuzz/regressions" / name;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    test::expect_error([&] { read_events(path); }, {name});
  }
  // The process is fine afterwards: a good file reads back.
  ScratchDir dir;
  EventStream ev;
  ev.width = 8;
  ev.height = 6;
  ev.t = {0.5, 0.75, 1.0};
  ev.x = {1, 7, 3};
  ev.y = {0, 5, 2};
  ev.p = {1, -1, 1};
  write_events_h5(dir / "good.h5", ev);
  const EventStream back = read_events(dir / "good.h5");
  EXPECT_EQ(back.width, 8);
  EXPECT_EQ(back.height, 6);
  EXPECT_EQ(back.t, ev.t);
  EXPECT_EQ(back.x, ev.x);
  EXPECT_EQ(back.y, ev.y);
  EXPECT_EQ(back.p, ev.p);
  const EventStream here = read_events_h5_in_process(dir / "good.h5");
  EXPECT_EQ(here.t, ev.t);
}

}  // namespace
}  // namespace prism3d::io

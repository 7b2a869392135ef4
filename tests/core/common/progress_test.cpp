#include "core/common/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace {

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[256];
  while (size_t n = std::fread(buf, 1, sizeof buf, f)) s.append(buf, n);
  return s;
}

TEST(Progress, PlainLinesWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  {
    prism3d::Progress p("train", 100, false, f);
    p.update(0);  // the first update always draws
    p.update(50, "loss 0.5");
    p.update(100);
    p.finish("done");
  }
  std::string s = read_all(f);
  std::fclose(f);
  EXPECT_NE(s.find("train 0/100"), std::string::npos) << s;
  EXPECT_NE(s.find("train 100/100"), std::string::npos) << s;  // finish() draws the end
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("done"), std::string::npos);
}

TEST(Progress, QuietPrintsNothing) {
  std::FILE* f = std::tmpfile();
  {
    prism3d::Progress p("x", 10, true, f);
    p.update(5);
  }
  EXPECT_TRUE(read_all(f).empty());
  std::fclose(f);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(prism3d::Progress::format_duration(65), "01:05");
  EXPECT_EQ(prism3d::Progress::format_duration(3725), "1:02:05");
  EXPECT_EQ(prism3d::Progress::format_duration(-1), "--:--");
}

}  // namespace

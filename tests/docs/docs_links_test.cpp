// The docs live in the repository: no file cites the old team docs outside it, and every
// docs/<name>.md#<anchor> that a source comment, the README or another doc cites exists, anchor included
// (anchors are GitHub's heading slugs, so the links also work on the web).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::path(PRISM3D_TESTS_DIR).parent_path();

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

bool is_source(const fs::path& p) {
  static const std::set<std::string> kExt = {".cpp", ".hpp", ".h",    ".inl",  ".c",    ".cmake", ".txt",
                                             ".sh",  ".md",  ".vert", ".frag", ".glsl", ".py"};
  return kExt.count(p.extension().string()) > 0;
}

// Every text file under the given repository folders (vendored third-party code and the frozen
// history excluded), plus the given single files.
std::vector<fs::path> files_under(const std::vector<std::string>& dirs, const std::vector<std::string>& files) {
  std::vector<fs::path> out;
  for (const auto& d : dirs) {
    if (!fs::is_directory(kRoot / d)) continue;
    for (const auto& e : fs::recursive_directory_iterator(kRoot / d)) {
      const std::string rel = fs::relative(e.path(), kRoot).generic_string();
      if (rel.find("third_party/") != std::string::npos || rel.rfind("docs/history/", 0) == 0) continue;
      if (e.is_regular_file() && is_source(e.path())) out.push_back(e.path());
    }
  }
  for (const auto& f : files)
    if (fs::is_regular_file(kRoot / f)) out.push_back(kRoot / f);
  std::sort(out.begin(), out.end());
  return out;
}

// GitHub's heading anchor: lower case, punctuation other than '-' and '_' dropped, spaces to '-'.
std::string github_slug(const std::string& heading) {
  std::string s;
  for (unsigned char c : heading) {
    if (c >= 'A' && c <= 'Z')
      s += static_cast<char>(c - 'A' + 'a');
    else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c >= 0x80)
      s += static_cast<char>(c);
    else if (c == ' ')
      s += '-';
  }
  return s;
}

// The anchors of a markdown file: its headings' slugs (outside fenced code; repeated headings get
// -1, -2, ... as on GitHub) and explicit <a id="..."> / <a name="..."> anchors.
std::set<std::string> anchors_of(const fs::path& md) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  bool fenced = false;
  static const std::regex kExplicit(R"(<a\s+(?:id|name)=\"([^\"]+)\")");
  for (std::string line : lines_of(read_text(md))) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (fenced) continue;
    for (std::sregex_iterator it(line.begin(), line.end(), kExplicit), end; it != end; ++it) out.insert((*it)[1]);
    const std::size_t hashes = line.find_first_not_of('#');
    if (hashes == 0 || hashes == std::string::npos || hashes > 6 || line[hashes] != ' ') continue;
    std::string text = line.substr(hashes + 1);
    text.erase(std::remove(text.begin(), text.end(), '`'), text.end());
    while (!text.empty() && text.back() == ' ') text.pop_back();
    const std::string slug = github_slug(text);
    const int n = seen[slug]++;
    out.insert(n == 0 ? slug : slug + "-" + std::to_string(n));
  }
  return out;
}

}  // namespace

TEST(DocsLinks, SlugsAreGitHubs) {
  EXPECT_EQ(github_slug("Blur model"), "blur-model");
  EXPECT_EQ(github_slug("SE(3) maths"), "se3-maths");
  EXPECT_EQ(github_slug("Measurements behind the code's choices"), "measurements-behind-the-codes-choices");
  EXPECT_EQ(github_slug("Training loop profile (2 threads)"), "training-loop-profile-2-threads");
  EXPECT_EQ(github_slug("PRISM3D-E"), "prism3d-e");
}

TEST(DocsLinks, AnchorsComeFromHeadingsOutsideCode) {
  const std::set<std::string> a = anchors_of(kRoot / "docs" / "method.md");
  EXPECT_TRUE(a.count("blur-model"));
  EXPECT_TRUE(a.count("contrast-threshold"));
  EXPECT_FALSE(a.count("no-such-section"));
  // A '#' comment inside a fenced shell block is not a heading.
  const std::set<std::string> b = anchors_of(kRoot / "docs" / "benchmarks.md");
  EXPECT_TRUE(b.count("training-loop-profile"));
  EXPECT_FALSE(b.count("another-seed-for-the-heavy-blur-pass"));
}

TEST(DocsLinks, NothingCitesTheOldDocsOutsideTheRepository) {
  // Built from pieces, so this file does not match what it looks for.
  const std::vector<std::string> banned = {std::string("../") + "shared/",      std::string("METH") + "OD §",
                                           std::string("METH") + "OD.md",       std::string("FORM") + "ATS.md",
                                           std::string("ARCHITEC") + "TURE.md", std::string("shared") + "/docs"};
  std::vector<std::string> hits;
  const auto files =
      files_under({"core", "app", "ui", "tests", "scripts", "docs", "cmake"}, {"README.md", "CMakeLists.txt"});
  for (const auto& f : files) {
    const auto lines = lines_of(read_text(f));
    for (std::size_t i = 0; i < lines.size(); ++i)
      for (const auto& b : banned)
        if (lines[i].find(b) != std::string::npos) {
          hits.push_back(fs::relative(f, kRoot).generic_string() + ":" + std::to_string(i + 1) + ": " + lines[i]);
          break;
        }
  }
  std::string all;
  for (const auto& h : hits) all += h + "\n";
  EXPECT_TRUE(hits.empty()) << "cite docs/*.md in the repository instead:\n" << all;
}

TEST(DocsLinks, EveryCitedDocAndAnchorExists) {
  // docs/<name>.md[#<anchor>] anywhere, and relative [text](<name>.md#<anchor>) links inside docs/*.md.
  static const std::regex kCited(R"(docs/([A-Za-z0-9_./-]+\.md)(#[A-Za-z0-9_-]+)?)");
  static const std::regex kRelative(R"(\]\(([A-Za-z0-9_./-]+\.md)(#[A-Za-z0-9_-]+)?\))");
  std::map<fs::path, std::set<std::string>> anchor_cache;
  std::vector<std::string> broken;
  std::size_t checked = 0;
  for (const auto& f : files_under({"core", "app", "ui", "tests", "scripts", "docs"}, {"README.md"})) {
    const std::string rel = fs::relative(f, kRoot).generic_string();
    const bool in_docs = rel.rfind("docs/", 0) == 0 && f.extension() == ".md";
    const auto lines = lines_of(read_text(f));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      auto check = [&](const fs::path& target, const std::string& name, const std::string& anchor) {
        ++checked;
        const std::string where = rel + ":" + std::to_string(i + 1) + ": ";
        if (!fs::is_regular_file(target)) {
          broken.push_back(where + "no file " + fs::relative(target, kRoot).generic_string());
          return;
        }
        if (anchor.empty()) return;
        auto& anchors = anchor_cache[target];
        if (anchors.empty()) anchors = anchors_of(target);
        if (!anchors.count(anchor.substr(1)))
          broken.push_back(where + "no heading for " + anchor + " in " + fs::relative(target, kRoot).generic_string());
      };
      const std::string& line = lines[i];
      for (std::sregex_iterator it(line.begin(), line.end(), kCited), end; it != end; ++it) {
        const std::string name = (*it)[1];
        // Only .md targets match, so docs/images/ and the like are not checked here.
        check(kRoot / "docs" / name, name, (*it)[2]);
      }
      if (in_docs)
        for (std::sregex_iterator it(line.begin(), line.end(), kRelative), end; it != end; ++it) {
          const std::string name = (*it)[1];
          if (name.rfind("docs/", 0) == 0) continue;  // already checked above
          check((f.parent_path() / name).lexically_normal(), fs::path(name).filename().string(), (*it)[2]);
        }
    }
  }
  std::string all;
  for (const auto& b : broken) all += b + "\n";
  EXPECT_TRUE(broken.empty()) << all;
  EXPECT_GT(checked, 50u) << "the scan found almost no citations: is PRISM3D_TESTS_DIR the tests folder?";
}

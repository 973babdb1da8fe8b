// The bad-scene corpus: each tests/scenes/bad/*.toml says on its first line which diagnostic it
// must produce first ("# expect: LINE:COL: PATH: MESSAGE"; without a path for TOML syntax
// errors), and the loader must produce exactly that, never a scene, never a crash.
#include "scene/load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace lightlab::scene {
namespace {

namespace fs = std::filesystem;

const fs::path kBadDir = fs::path(LIGHTLAB_SOURCE_DIR) / "tests" / "scenes" / "bad";

std::vector<fs::path> badScenes() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Expectation {
  int line = 0;
  int column = 0;
  std::string rest;  // "PATH: MESSAGE", or "MESSAGE" when there is no path
};

// Parses "# expect: LINE:COL: REST".
std::optional<Expectation> readExpectation(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string prefix = "# expect: ";
  if (!first.starts_with(prefix)) return std::nullopt;
  Expectation e;
  const std::string body = first.substr(prefix.size());
  const auto colon1 = body.find(':');
  const auto colon2 = body.find(": ", colon1 + 1);
  if (colon1 == std::string::npos || colon2 == std::string::npos) return std::nullopt;
  e.line = std::stoi(body.substr(0, colon1));
  e.column = std::stoi(body.substr(colon1 + 1, colon2 - colon1 - 1));
  e.rest = body.substr(colon2 + 2);
  return e;
}

class BadScene : public testing::TestWithParam<fs::path> {};

TEST_P(BadScene, FirstDiagnosticIsTheExpectedOne) {
  const fs::path file = GetParam();
  const auto expected = readExpectation(file);
  ASSERT_TRUE(expected) << file << ": the first line must be '# expect: LINE:COL: PATH: MESSAGE'";
  const LoadResult result = loadScene(file.string());
  EXPECT_FALSE(result.ok());
  ASSERT_FALSE(result.diagnostics.empty());
  const Diagnostic& d = result.diagnostics.front();
  EXPECT_EQ(d.file, file.string());
  EXPECT_EQ(d.line, expected->line);
  EXPECT_EQ(d.column, expected->column);
  EXPECT_EQ(d.path.empty() ? d.message : d.path + ": " + d.message, expected->rest);
  // The formatted form: location, then the source line, then a caret under the column.
  const std::string formatted = d.format();
  EXPECT_TRUE(formatted.starts_with(file.string() + ":" + std::to_string(expected->line) + ":" +
                                    std::to_string(expected->column) +
                                    ": error: " + expected->rest + "\n  "))
      << formatted;
  const auto caretLine = formatted.substr(formatted.rfind('\n') + 1);
  EXPECT_EQ(caretLine.size(), 2u + static_cast<std::size_t>(expected->column))
      << "caret under column " << expected->column << ":\n"
      << formatted;  // the corpus is ASCII without tabs: one byte per column
  EXPECT_EQ(caretLine.back(), '^');
  // Diagnostics come in file order.
  for (std::size_t i = 1; i < result.diagnostics.size(); ++i) {
    const Diagnostic& a = result.diagnostics[i - 1];
    const Diagnostic& b = result.diagnostics[i];
    EXPECT_LE(std::pair(a.line, a.column), std::pair(b.line, b.column));
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadScene, testing::ValuesIn(badScenes()),
                         [](const testing::TestParamInfo<fs::path>& info) {
                           std::string name = info.param.stem().string();
                           for (char& c : name) {  // gtest names: letters, digits, '_'
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(BadSceneCorpus, HasAtLeastThirtyDistinctCases) {
  const auto files = badScenes();
  EXPECT_GE(files.size(), 30u);
  std::set<std::string> messages;
  for (const auto& f : files) {
    if (const auto e = readExpectation(f)) messages.insert(e->rest);
  }
  EXPECT_EQ(messages.size(), files.size()) << "two corpus files expect the same diagnostic";
}

TEST(BadSceneCorpus, UnreadableFileIsADiagnosticAtZero) {
  const std::string path = (kBadDir / "does-not-exist.toml").string();
  const LoadResult result = loadScene(path);
  EXPECT_FALSE(result.ok());
  ASSERT_EQ(result.diagnostics.size(), 1u);
  EXPECT_EQ(result.diagnostics[0].line, 0);
  EXPECT_EQ(result.diagnostics[0].column, 0);
  EXPECT_EQ(result.diagnostics[0].file, path);
  EXPECT_EQ(result.diagnostics[0].format(),
            path + ":0:0: error: cannot read the file: No such file or directory");
  const LoadResult directory = loadScene(kBadDir.string());
  ASSERT_EQ(directory.diagnostics.size(), 1u);
  EXPECT_EQ(directory.diagnostics[0].message, "cannot read the file: a directory");
}

TEST(BadSceneCorpus, EveryErrorIsCollected) {
  const LoadResult result = parseScene(R"([image]
width = 0
height = "x"

[[objects]]
mesh = "torus"
slices = 3
material = { shinyness = 3, diffuse = [1, 2, 3, inf] }
)",
                                       "multi.toml");
  ASSERT_EQ(result.diagnostics.size(), 5u);
  EXPECT_EQ(result.diagnostics[0].path, "image.width");
  EXPECT_EQ(result.diagnostics[1].path, "image.height");
  EXPECT_EQ(result.diagnostics[2].path, "objects[0].slices");
  EXPECT_EQ(result.diagnostics[3].path, "objects[0].material.shinyness");
  EXPECT_EQ(result.diagnostics[4].path, "objects[0].material.diffuse[3]");
  EXPECT_EQ(result.diagnostics[4].line, 8);
  EXPECT_EQ(result.diagnostics[4].column, 49);  // "inf" starts at byte 49 of the line
}

TEST(BadSceneCorpus, CaretFollowsTabsAndCodepoints) {
  Diagnostic d;
  d.file = "f.toml";
  d.line = 3;
  d.column = 6;
  d.path = "x";
  d.message = "m";
  d.sourceLine = "\t\xC3\xA9 = 1";  // tab, é (two bytes, one column), " = 1"
  EXPECT_EQ(d.format(), "f.toml:3:6: error: x: m\n  \t\xC3\xA9 = 1\n  \t    ^");
  d.path.clear();
  EXPECT_EQ(d.format(), "f.toml:3:6: error: m\n  \t\xC3\xA9 = 1\n  \t    ^");
}

}  // namespace
}  // namespace lightlab::scene

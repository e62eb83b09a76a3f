#include "semmap/core/output_guard.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace semmap {
namespace {

namespace fs = std::filesystem;

std::string refusal(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  try {
    check_outputs_apart(inputs, outputs);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class OutputGuard : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("semmap_output_guard_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_ + "/in");
    std::ofstream(dir_ + "/in/X.pcd") << "x";
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  std::string dir_;
};

TEST_F(OutputGuard, AnOutputThatIsContainsOrLiesInsideAnInputIsRefusedNamingBoth) {
  const std::string x = dir_ + "/in/X.pcd";
  EXPECT_EQ(refusal({{"cloud", x}}, {{"--out", x}}),
            "--out " + x + " is the input cloud " + x + ": refusing to overwrite an input (choose another --out)");
  // The same file by another spelling.
  EXPECT_NE(refusal({{"cloud", x}}, {{"--out", dir_ + "/in/../in/./X.pcd"}}).find("is the input cloud"), std::string::npos);
  fs::create_symlink(dir_ + "/in", dir_ + "/link");
  EXPECT_NE(refusal({{"cloud", x}}, {{"--out", dir_ + "/link/X.pcd"}}).find("is the input cloud"), std::string::npos);
  EXPECT_NE(refusal({{"--scans", dir_ + "/in/"}}, {{"--out", dir_ + "/in"}}).find("is the input --scans"), std::string::npos);
  // A folder output around an input; an output inside an input folder.
  EXPECT_NE(refusal({{"cloud", x}}, {{"--out", dir_}}).find("--out " + dir_ + " contains the input cloud " + x),
            std::string::npos);
  EXPECT_NE(refusal({{"--scans", dir_ + "/in"}}, {{"--out", dir_ + "/in/map"}})
                .find("--out " + dir_ + "/in/map lies inside the input --scans " + dir_ + "/in"),
            std::string::npos);
  // Apart: siblings, and names that only share a prefix.
  EXPECT_EQ(refusal({{"cloud", x}}, {{"--out", dir_ + "/in/X.json"}}), "");
  EXPECT_EQ(refusal({{"--scans", dir_ + "/in"}}, {{"--out", dir_ + "/in2"}}), "");
  EXPECT_EQ(refusal({{"--map", ""}}, {{"--out", dir_ + "/out"}}), "");
}

TEST_F(OutputGuard, FolderWriteProblemsAreFoundWithoutCreatingAnything) {
  EXPECT_EQ(folder_write_problem(dir_ + "/a/b/c"), std::nullopt);
  EXPECT_FALSE(fs::exists(dir_ + "/a"));
  EXPECT_EQ(folder_write_problem(dir_ + "/in"), std::nullopt);
  EXPECT_EQ(folder_write_problem(dir_ + "/in/X.pcd"), dir_ + "/in/X.pcd: the output folder exists and is not a folder");
  EXPECT_EQ(folder_write_problem(dir_ + "/in/X.pcd/sub"),
            dir_ + "/in/X.pcd/sub: cannot be created: " + dir_ + "/in/X.pcd exists and is not a folder");
  if (::geteuid() != 0) {  // root writes anywhere
    fs::permissions(dir_ + "/in", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_NE(folder_write_problem(dir_ + "/in").value_or("").find("the output folder is not writable"), std::string::npos);
    EXPECT_NE(folder_write_problem(dir_ + "/in/new").value_or("").find("cannot be created: " + dir_ + "/in is not writable"),
              std::string::npos);
    fs::permissions(dir_ + "/in", fs::perms::owner_all);
  }
}

TEST_F(OutputGuard, StagedFilesAppearOnlyOnCommit) {
  {
    OutputStage stage(dir_ + "/out");
    std::ofstream(stage.path("a.txt")) << "new";
    std::ofstream(stage.path("sub/b.txt")) << "b";
    EXPECT_FALSE(fs::exists(dir_ + "/out/a.txt"));
    stage.commit();
  }
  EXPECT_TRUE(fs::exists(dir_ + "/out/a.txt"));
  EXPECT_TRUE(fs::exists(dir_ + "/out/sub/b.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ + "/out"), fs::directory_iterator()), 2);  // no staging left
  {
    // A run that fails before commit leaves the old file as it was, and no partial one.
    OutputStage stage(dir_ + "/out");
    std::ofstream(stage.path("a.txt")) << "half";
  }
  std::ifstream in(dir_ + "/out/a.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ + "/out"), fs::directory_iterator()), 2);
}

}  // namespace
}  // namespace semmap

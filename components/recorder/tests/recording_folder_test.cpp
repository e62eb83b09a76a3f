#include "semmap/recorder/recording_folder.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <gtest/gtest.h>

namespace semmap::recorder {
namespace {

namespace fs = std::filesystem;

class RecordingFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("semmap_recording_folder_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = (root_ / "rec").string();
  }
  void TearDown() override { fs::remove_all(root_); }

  static void touch(const fs::path& path) {
    fs::create_directories(path.parent_path());
    std::ofstream(path.string()) << "x";
  }

  fs::path root_;
  std::string out_;
};

TEST_F(RecordingFolderTest, ARobotIdThatIsAPathIsRefusedAndNothingIsWrittenOutside) {
  RecordingFolder folder(out_, false);
  folder.claim();
  for (const std::string& id : std::vector<std::string>{"../../../../x", "..", ".", "a/b", "robot\n2026 INFO forged", "", std::string(65, 'a')}) {
    EXPECT_THROW(folder.robot_dir(id), RecordingFolderError) << id;
  }
  EXPECT_FALSE(fs::exists(root_ / "x"));
  std::size_t entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(root_)) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1u);  // the manifest only
  EXPECT_EQ(folder.robot_dir("robot_1-a"), (fs::path(out_) / "robot_1-a").string());
}

TEST_F(RecordingFolderTest, ASecondRunIsRefusedUnlessItReplacesExactlyWhatTheFirstWrote) {
  {
    RecordingFolder first(out_, false);
    first.claim();
    touch(fs::path(first.robot_dir("robot1")) / "scans" / "000077.pcd");
    touch(first.top_level_file("status.csv"));
  }
  touch(fs::path(out_) / "notes.txt");  // the user's own file in out_dir
  EXPECT_THROW(RecordingFolder(out_, false).check(), RecordingFolderError);
  EXPECT_THROW(RecordingFolder(out_, false).claim(), RecordingFolderError);
  EXPECT_TRUE(fs::exists(fs::path(out_) / "robot1" / "scans" / "000077.pcd"));  // refused: untouched

  RecordingFolder second(out_, true);
  second.claim();
  EXPECT_FALSE(fs::exists(fs::path(out_) / "robot1"));     // no stale PCD beside a new index
  EXPECT_FALSE(fs::exists(fs::path(out_) / "status.csv"));
  EXPECT_TRUE(fs::exists(fs::path(out_) / "notes.txt"));   // not the recorder's: kept
}

TEST_F(RecordingFolderTest, AFolderItDidNotWriteIsNeverWrittenInto) {
  touch(fs::path(out_) / "robot2" / "old.pcd");  // an earlier run without a manifest, or anything else
  RecordingFolder folder(out_, true);
  folder.claim();
  EXPECT_THROW(folder.robot_dir("robot2"), RecordingFolderError);
  EXPECT_TRUE(fs::exists(fs::path(out_) / "robot2" / "old.pcd"));
}

TEST_F(RecordingFolderTest, ARestartWithinTheSameRunResumesItsOwnRecording) {
  {
    RecordingFolder first(out_, false, "run-42");
    first.claim();
    touch(fs::path(first.robot_dir("robot1")) / "a.pcd");
  }
  RecordingFolder restarted(out_, false, "run-42");
  restarted.claim();
  EXPECT_TRUE(fs::exists(fs::path(out_) / "robot1" / "a.pcd"));
  EXPECT_NO_THROW(restarted.robot_dir("robot1"));
  EXPECT_THROW(RecordingFolder(out_, false, "run-43").check(), RecordingFolderError);
}

}  // namespace
}  // namespace semmap::recorder

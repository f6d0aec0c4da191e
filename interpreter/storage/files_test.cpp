// Unit tests of file reading and atomic saving: failures leave the original alone.
#include "spbd/storage/files.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace spbd::storage {
namespace {

class Files : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spbd_files_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  size_t entries() const { return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), {})); }
  fs::path dir_;
};

TEST_F(Files, ReadsAWholeFile) {
  std::ofstream(path("a")) << "task t {}\n";
  ReadResult r = read_file(path("a"), 1 << 20);
  ASSERT_TRUE(r.text.has_value()) << r.error;
  EXPECT_EQ(*r.text, "task t {}\n");
}

TEST_F(Files, NamesTheFileItCannotRead) {
  ReadResult r = read_file(path("missing"), 1 << 20);
  EXPECT_FALSE(r.text.has_value());
  EXPECT_EQ(r.error, "cannot read '" + path("missing") + "': No such file or directory");
}

TEST_F(Files, RefusesFilesLargerThanTheLimit) {
  std::ofstream(path("big")) << std::string(2000, 'x');
  ReadResult r = read_file(path("big"), 1000);
  EXPECT_FALSE(r.text.has_value());
  EXPECT_NE(r.error.find("larger than"), std::string::npos);
}

TEST_F(Files, SavesAndKeepsPermissions) {
  std::ofstream(path("a")) << "old";
  ::chmod(path("a").c_str(), 0600);
  EXPECT_EQ(save_atomically(path("a"), "new"), "");
  EXPECT_EQ(slurp(path("a")), "new");
  struct stat st {};
  ::stat(path("a").c_str(), &st);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(entries(), 1u);  // no temporary file left
}

// A new file gets 0666 less the umask, as any program's new file (not mkstemp's 0600).
TEST_F(Files, ANewFileGetsTheUsersUmask) {
  mode_t before = ::umask(022);
  ASSERT_EQ(save_atomically(path("open"), "task t {}\n"), "");
  ::umask(077);
  ASSERT_EQ(save_atomically(path("private"), "task t {}\n"), "");
  ::umask(before);
  struct stat st {};
  ASSERT_EQ(::stat(path("open").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0644u);
  ASSERT_EQ(::stat(path("private").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
}

TEST_F(Files, AFailedRenameLeavesTheTargetAndNoTemporaryFile) {
  fs::create_directories(dir_ / "target");  // a file cannot replace a folder
  std::ofstream(dir_ / "target" / "inside") << "kept";
  std::string error = save_atomically(path("target"), "text");
  EXPECT_NE(error.find("cannot save '" + path("target") + "'"), std::string::npos) << error;
  EXPECT_TRUE(fs::is_directory(dir_ / "target"));
  EXPECT_EQ(slurp((dir_ / "target" / "inside").string()), "kept");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(Files, SavingIntoAMissingFolderSaysWhy) {
  std::string error = save_atomically(path("no/such/a.task"), "text");
  EXPECT_NE(error.find("cannot create a temporary file"), std::string::npos) << error;
}

}  // namespace
}  // namespace spbd::storage

// Files named by a service's caller (config/file_access.hpp): read only regular files under the
// configured directories, within a size, never blocking (a FIFO is refused before it is read);
// written only into the configured directory. What a caller on the network tried: /etc/shadow, a
// FIFO (it blocked the run service for 205 s), /dev/zero (read until memory ran out), a directory.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "pmfbc_motion/config/file_access.hpp"

namespace pmfbc_motion {
namespace {

namespace fs = std::filesystem;

class FileAccess : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("pmfbc_file_access_" + std::to_string(getpid()));
    fs::create_directories(root_ / "programs");
    std::ofstream(root_ / "programs" / "part.ngc") << "G1 X1 F100\n";
  }
  void TearDown() override { fs::remove_all(root_); }

  // The message of the refusal of `name`, "" when it was read.
  std::string refusal(const std::string& name, std::size_t max_bytes = 1 << 20) {
    try {
      readCallerFile(name, {programs()}, max_bytes, "program");
      return "";
    } catch (const FileAccessError& e) {
      return e.what();
    }
  }
  std::string programs() const { return (root_ / "programs").string(); }

  fs::path root_;
};

TEST_F(FileAccess, ReadsAFileOfItsDirectoriesByPathOrName) {
  EXPECT_EQ(readCallerFile(programs() + "/part.ngc", {programs()}, 1000, "program"),
            "G1 X1 F100\n");
  EXPECT_EQ(readCallerFile("part.ngc", {"/nonexistent", programs()}, 1000, "program"),
            "G1 X1 F100\n");
  EXPECT_NE(refusal("other.ngc").find("program 'other.ngc': not found in " + programs()),
            std::string::npos)
      << refusal("other.ngc");
}

TEST_F(FileAccess, RefusesWhatIsNotARegularFileInItsDirectoriesWithoutQuotingIt) {
  const std::string shadow = refusal("/etc/shadow");
  EXPECT_NE(shadow.find("program '/etc/shadow' is not in a directory programs are read from"),
            std::string::npos)
      << shadow;
  EXPECT_EQ(shadow.find("root:"), std::string::npos) << "quotes the file";
  // A link inside that leads outside.
  fs::create_symlink("/etc/passwd", root_ / "programs" / "link.ngc");
  EXPECT_NE(refusal(programs() + "/link.ngc").find("is not in a directory"), std::string::npos);
  // A FIFO: refused at once, not read (a read would wait for a writer for ever).
  const std::string fifo = programs() + "/fifo.ngc";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NE(refusal(fifo).find("is not a regular file"), std::string::npos) << refusal(fifo);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  // A directory, a device, a file too large (sparse: 64 MiB in no time).
  fs::create_directories(root_ / "programs" / "dir.ngc");
  EXPECT_NE(refusal(programs() + "/dir.ngc").find("is not a regular file"), std::string::npos);
  EXPECT_NE(refusal("/dev/zero").find("is not in a directory"), std::string::npos);
  const fs::path big = root_ / "programs" / "big.ngc";
  std::ofstream(big).close();
  fs::resize_file(big, 64u << 20);
  EXPECT_NE(refusal(big.string()).find("is 67108864 bytes, more than the 1048576 allowed"),
            std::string::npos)
      << refusal(big.string());
  EXPECT_NE(refusal("/nonexistent/part.ngc").find("cannot read it: No such file or directory"),
            std::string::npos);
  try {
    readCallerFile("part.ngc", {}, 1000, "program");
    FAIL() << "read with no directory configured";
  } catch (const FileAccessError& e) {
    EXPECT_NE(std::string(e.what()).find("no directory is configured"), std::string::npos);
  }
}

TEST_F(FileAccess, WritesOnlyIntoItsDirectory) {
  const std::string data = (root_ / "data").string();  // made on first use
  EXPECT_EQ(callerWritePath("plants.yaml", data, "plants file"), data + "/plants.yaml");
  EXPECT_EQ(callerWritePath(data + "/plants.yaml", data, "plants file"), data + "/plants.yaml");
  const auto refused = [&](const std::string& name) {
    try {
      callerWritePath(name, data, "plants file");
      return std::string();
    } catch (const FileAccessError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_NE(refused("/etc/cron.d/plants").find("is not in the directory plants files are written"),
            std::string::npos)
      << refused("/etc/cron.d/plants");
  EXPECT_NE(refused(data + "/../plants.yaml").find("is not in the directory"), std::string::npos);
  fs::create_symlink("/etc/passwd", fs::path(data) / "link.yaml");
  EXPECT_NE(refused("link.yaml").find("exists and is not a regular file"), std::string::npos)
      << refused("link.yaml");
}

}  // namespace
}  // namespace pmfbc_motion

#include "core/common/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/temp_dir.h"

namespace mirage::common {
namespace {

using ::mirage::testing::ListDir;
using ::mirage::testing::ScopedTestDir;

using ::testing::HasSubstr;

bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

TEST(AtomicFileTest, WriteThenReadBack) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/data.bin";
  std::string contents = "hello";
  contents.push_back('\0');
  contents += "world\n\xff";
  ASSERT_TRUE(WriteFileAtomically(path, contents).ok());
  absl::StatusOr<std::string> read = ReadFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(*read, contents);
  struct stat st;
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(AtomicFileTest, EmptyAndLargeContents) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  ASSERT_TRUE(WriteFileAtomically(dir + "/empty", "").ok());
  absl::StatusOr<std::string> empty = ReadFile(dir + "/empty");
  ASSERT_TRUE(empty.ok()) << empty.status();
  EXPECT_EQ(*empty, "");

  std::string big(3 << 20, '\0');
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 2654435761u >> 13);
  ASSERT_TRUE(WriteFileAtomically(dir + "/big", big).ok());
  absl::StatusOr<std::string> read = ReadFile(dir + "/big");
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_TRUE(*read == big);
}

TEST(AtomicFileTest, OverwriteReplacesTheWholeFile) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/file.txt";
  ASSERT_TRUE(WriteFileAtomically(path, "a much longer first version").ok());
  ASSERT_TRUE(WriteFileAtomically(path, "short").ok());
  absl::StatusOr<std::string> read = ReadFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(*read, "short");
}

TEST(AtomicFileTest, LeavesNoTemporaryFiles) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(
        WriteFileAtomically(dir + "/f", std::string(static_cast<size_t>(i) * 100, 'x')).ok());
  }
  ASSERT_TRUE(WriteFileAtomically(dir + "/g", "g").ok());
  std::vector<std::string> names = ListDir(dir);
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("f", "g"));
  for (const std::string& name : names) EXPECT_THAT(name, ::testing::Not(HasSubstr(".tmp.")));
}

TEST(AtomicFileTest, RelativePathInCurrentDirectory) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  char old_cwd[4096];
  ASSERT_NE(getcwd(old_cwd, sizeof(old_cwd)), nullptr);
  ASSERT_EQ(chdir(dir.c_str()), 0);
  const absl::Status s = WriteFileAtomically("relative.txt", "rel");
  absl::StatusOr<std::string> read = ReadFile("relative.txt");
  ASSERT_EQ(chdir(old_cwd), 0);
  ASSERT_TRUE(s.ok()) << s;
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(*read, "rel");
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("relative.txt"));
}

TEST(AtomicFileTest, MissingDirectoryFailsNamingThePathAndLeavesNothing) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/no/such/dir/out.bin";
  const absl::Status s = WriteFileAtomically(path, "data");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(s.message()), HasSubstr(path));
  EXPECT_FALSE(Exists(path));
  EXPECT_TRUE(ListDir(dir).empty());
}

TEST(AtomicFileTest, FailedRenameLeavesNoTemporaryAndKeepsTarget) {
  // The target is a non-empty directory: the temporary file is written but the rename fails.
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string target = dir + "/target";
  ASSERT_EQ(mkdir(target.c_str(), 0755), 0);
  ASSERT_TRUE(WriteFileAtomically(target + "/inside", "keep").ok());
  const absl::Status s = WriteFileAtomically(target, "data");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(std::string(s.message()), HasSubstr(target));
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("target"));
  absl::StatusOr<std::string> inside = ReadFile(target + "/inside");
  ASSERT_TRUE(inside.ok());
  EXPECT_EQ(*inside, "keep");
}

TEST(AtomicFileTest, ReadMissingFileIsNotFoundNamingThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/missing.bin";
  absl::StatusOr<std::string> read = ReadFile(path);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(read.status().message()), HasSubstr(path));
}

TEST(AtomicFileTest, ReadDirectoryIsAnErrorNamingThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  absl::StatusOr<std::string> read = ReadFile(dir);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(read.status().message()), HasSubstr(dir));
}

}  // namespace
}  // namespace mirage::common

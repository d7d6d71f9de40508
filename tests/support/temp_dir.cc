#include "tests/support/temp_dir.h"

#include <dirent.h>
#include <ftw.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include "gtest/gtest.h"

namespace mirage::testing {

ScopedTestDir::ScopedTestDir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  path_ = ::testing::TempDir();
  if (path_.empty() || path_.back() != '/') path_ += '/';
  path_ += std::string(info ? info->test_suite_name() : "mirage") + "_" +
           (info ? info->name() : "test") + "_" + std::to_string(getpid());
  Remove();
  EXPECT_EQ(mkdir(path_.c_str(), 0755), 0) << path_;
}

ScopedTestDir::~ScopedTestDir() { Remove(); }

void ScopedTestDir::Remove() const {
  nftw(
      path_.c_str(), [](const char* p, const struct stat*, int, FTW*) { return remove(p); }, 16,
      FTW_DEPTH | FTW_PHYS);
}

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return names;
  while (dirent* e = readdir(d)) {
    if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) {
      names.push_back(e->d_name);
    }
  }
  closedir(d);
  return names;
}

}  // namespace mirage::testing

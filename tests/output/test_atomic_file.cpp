#include "io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <utility>

#include "temp_dir.hpp"

namespace nmmkit::io {
namespace {

namespace fs = std::filesystem;
using AtomicFile = testing::TempDirTest;

TEST_F(AtomicFile, TempNameIsInTheSameFolder) {
  const fs::path t = temp_path_for(dir() / "a.txt");
  EXPECT_EQ(t.parent_path(), dir());
  EXPECT_EQ(t.filename().string(), "a.txt.tmp-" + std::to_string(::getpid()));
}

TEST_F(AtomicFile, WriteFileAtomicWritesAndReplaces) {
  const fs::path p = dir() / "a.txt";
  write_file_atomic(p, "first");
  EXPECT_EQ(read(p), "first");
  write_file_atomic(p, std::string("second\0binary", 13));
  EXPECT_EQ(read(p), std::string("second\0binary", 13));
  EXPECT_EQ(count_temp_files(), 0);
}

TEST_F(AtomicFile, WriteIntoMissingFolderThrowsAndLeavesNothing) {
  EXPECT_THROW(write_file_atomic(dir() / "missing" / "a.txt", "x"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir() / "missing"));
}

TEST_F(AtomicFile, AppearsOnlyOnCommit) {
  const fs::path p = dir() / "b.txt";
  AtomicOutputFile f(p);
  f.stream() << "line 1\n";
  EXPECT_TRUE(fs::exists(f.temp_path()));
  EXPECT_FALSE(fs::exists(p));
  f.stream() << "line 2\n";
  f.commit();
  EXPECT_TRUE(f.committed());
  EXPECT_EQ(read(p), "line 1\nline 2\n");
  EXPECT_FALSE(fs::exists(f.temp_path()));
  EXPECT_THROW(f.commit(), std::logic_error);
}

TEST_F(AtomicFile, UncommittedRemovesTempAndNeverCreatesFinal) {
  const fs::path p = dir() / "c.txt";
  fs::path temp;
  {
    AtomicOutputFile f(p);
    temp = f.temp_path();
    f.stream() << "half a file";
    EXPECT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(AtomicFile, UncommittedKeepsThePreviousVersion) {
  const fs::path p = dir() / "d.txt";
  write_file_atomic(p, "old, complete");
  try {
    AtomicOutputFile f(p);
    f.stream() << "new, trunc";
    throw std::runtime_error("the run stops here");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read(p), "old, complete");
  EXPECT_EQ(count_temp_files(), 0);
}

TEST_F(AtomicFile, MovedFromDoesNotRemoveTheTemp) {
  const fs::path p = dir() / "e.txt";
  AtomicOutputFile a(p);
  a.stream() << "moved ";
  {
    AtomicOutputFile b(std::move(a));
    b.stream() << "along";
    b.commit();
  }
  EXPECT_EQ(read(p), "moved along");
}

}  // namespace
}  // namespace nmmkit::io

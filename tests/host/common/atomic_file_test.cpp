// Atomic output files (host/common/atomic_file.h).
#include "host/common/atomic_file.h"

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

TEST(AtomicFile, WritesTheContentAndLeavesNoTemporaryBehind) {
  test::TemporaryDirectory directory;
  const auto path = directory.path() / "out.csv";
  write_file_atomically(path, "a,b\n1,2\n");
  EXPECT_EQ(test::read_file(path), "a,b\n1,2\n");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(directory.path())) {
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, ReplacesAnExistingFileWhole) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("out.txt", "old content that is longer");
  write_file_atomically(path, "new");
  EXPECT_EQ(test::read_file(path), "new");
}

TEST(AtomicFile, MissingFolderIsAnInputErrorNamingThePath) {
  test::TemporaryDirectory directory;
  const auto path = directory.path() / "no" / "such" / "folder" / "out.txt";
  try {
    write_file_atomically(path, "x");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace ep

// The bus recording (host/common/candump_log.h) in candump -L format, read back
// (host/common/candump_file.h); malformed lines are refused by number.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "host/common/candump_file.h"
#include "host/common/candump_log.h"
#include "host/common/input_error.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

TEST(CandumpLog, WritesCanplayerLinesThatReadBackExactly) {
  test::TemporaryDirectory directory;
  const auto path = directory.path() / "bus.log";
  {
    CandumpLog log(path, "vcan0");
    const std::array<std::uint8_t, 8> command{0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF};
    const std::array<std::uint8_t, 0> sync{};
    log.frame(0.005, 0x080, sync);
    log.frame(0.005001, 0x001, command);
    log.finish();
  }
  std::ifstream stream(path);
  std::string first, second;
  std::getline(stream, first);
  std::getline(stream, second);
  EXPECT_EQ(first, "(0.005000) vcan0 080#");
  EXPECT_EQ(second, "(0.005001) vcan0 001#7FFF7FF0000007FF");
  const std::vector<LoggedFrame> frames = read_candump_file(path);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].frame.id, 0x080u);
  EXPECT_EQ(frames[0].frame.size, 0);
  EXPECT_EQ(frames[1].interface, "vcan0");
  EXPECT_DOUBLE_EQ(frames[1].time_s, 0.005001);
  EXPECT_EQ(frames[1].frame.size, 8);
  EXPECT_EQ(frames[1].frame.data[7], 0xFF);
}

TEST(CandumpLog, NothingIsWrittenUntilFinished) {
  test::TemporaryDirectory directory;
  const auto path = directory.path() / "bus.log";
  {
    CandumpLog log(path, "vcan0");
    const std::array<std::uint8_t, 1> data{1};
    log.frame(1.0, 0x001, data);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CandumpFile, RefusesMalformedLinesByNumber) {
  test::TemporaryDirectory directory;
  for (const char* line : {"vcan0 123#00", "(1.0) vcan0 123-00", "(1.0) vcan0 123#0",
                                  "(x) vcan0 123#00", "(1.0) vcan0 12345678#00",
                                  "(1.0) vcan0 123#000000000000000000"}) {
    const auto path = directory.write("bad.log", "(0.5) vcan0 080#\n" + std::string(line) + "\n");
    try {
      read_candump_file(path);
      FAIL() << "accepted: " << line;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("line 2"), std::string::npos) << error.what();
    }
  }
}

TEST(CandumpFile, SaysARecordingCutOffMidLineIsTruncated) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("cut.log", "(0.5) vcan0 080#\n(0.5) vcan0 00");
  try {
    read_candump_file(path);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("line 2 is cut short"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace ep

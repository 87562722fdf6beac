#include "firmware/linux/firmware_options.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/linux/firmware_error.h"
#include "shared/telemetry/telemetry_topics.h"

namespace ep::firmware {
namespace {

FirmwareOptions parse(std::vector<const char*> arguments) {
  arguments.insert(arguments.begin(), "ep-firmware");
  return parse_firmware_options(int(arguments.size()), arguments.data());
}

std::string refusal(std::vector<const char*> arguments) {
  try {
    parse(arguments);
  } catch (const FirmwareError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(FirmwareOptions, DefaultsAreTheDeclaredOnes) {
  const FirmwareOptions options = parse({"--weights", "w.epw", "--can", "can0,can1"});
  EXPECT_EQ(options.weights, "w.epw");
  EXPECT_EQ(options.interfaces, (std::vector<std::string>{"can0", "can1"}));
  EXPECT_EQ(options.realtime.priority, RealtimeRequest{}.priority);
  EXPECT_EQ(options.realtime.cpu, RealtimeRequest{}.cpu);
  EXPECT_EQ(options.dds_domain, telemetry::kDefaultDomain);
  EXPECT_EQ(options.tick, TickSource::timer);
  EXPECT_EQ(options.status_every_s, 1.0);
  EXPECT_EQ(options.max_ticks, 0u);
}

TEST(FirmwareOptions, GivenValuesAreTaken) {
  const FirmwareOptions options = parse(
      {"--weights", "w.epw", "--can", "vcan0", "--tick", "sync", "--priority", "0", "--cpu", "1",
       "--max-ticks", "400", "--status-every", "5", "--no-dds", "--calibrate", "p.json"});
  EXPECT_EQ(options.tick, TickSource::sync);
  EXPECT_EQ(options.realtime.priority, 0);
  EXPECT_EQ(options.realtime.cpu, 1);
  EXPECT_EQ(options.max_ticks, 400u);
  EXPECT_EQ(options.status_every_s, 5.0);
  EXPECT_EQ(options.plan, "p.json");
#ifdef EP_HAVE_DDS
  EXPECT_FALSE(options.dds);
#endif
}

TEST(FirmwareOptions, BadValuesAreRefusedNamingTheOptionAndItsRange) {
  EXPECT_EQ(refusal({"--weights", "w", "--can", "c", "--priority", "100"}),
            "option '--priority' is out of range: 100 is not in [0, 99]");
  EXPECT_EQ(refusal({"--weights", "w", "--can", "c", "--status-every", "x"}),
            "option '--status-every' expects an integer in [1, 3600] s, got 'x'");
  EXPECT_EQ(refusal({"--weights", "--can", "c"}), "option '--weights' needs a value (see --help)");
  EXPECT_EQ(refusal({"--weights", "w", "--can", "c", "--tick", "fast"}),
            "--tick expects timer or sync, got 'fast'");
  EXPECT_EQ(refusal({"--weights", "w", "--can", "c", "--speed", "1"}),
            "unknown option '--speed' (see --help)");
  EXPECT_EQ(refusal({"--can", "c"}), "--weights FILE.epw is required");
  EXPECT_EQ(refusal({"--weights", "w", "--can", "a,,b"}), "--can has an empty interface name");
}

TEST(FirmwareOptions, HelpAndVersionNeedNothingElse) {
  EXPECT_TRUE(parse({"--help"}).help);
  EXPECT_TRUE(parse({"-h"}).help);
  EXPECT_TRUE(parse({"--version"}).version);
}

TEST(FirmwareOptions, UsageListsEveryOptionWithItsDeclaredDefault) {
  const std::string usage = usage_text();
  EXPECT_NE(usage.find("  --priority N  default " + std::to_string(RealtimeRequest{}.priority) +
                       ", range [0, 99]\n"),
            std::string::npos)
      << usage;
  EXPECT_NE(usage.find("  --dds-domain N  default " + std::to_string(telemetry::kDefaultDomain) +
                       ", range [0, " + std::to_string(telemetry::kLargestDomain) + "]\n"),
            std::string::npos);
  for (const char* option :
       {"--weights", "--can", "--tick", "--actuators", "--dds-profile", "--no-dds", "--key",
        "--cpu", "--max-ticks", "--calibrate", "--status-every", "--version", "--help"}) {
    const std::size_t at = usage.find(std::string("\n  ") + option);
    ASSERT_NE(at, std::string::npos) << option;
    const char after = usage[at + 3 + std::string(option).size()];
    EXPECT_TRUE(after == ' ' || after == '\n') << option;
  }
}

}  // namespace
}  // namespace ep::firmware

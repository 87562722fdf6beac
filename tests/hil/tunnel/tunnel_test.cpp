// The tunnel between the harness and its agent in the VM, without a VM: the message stream
// (split anywhere, refused when it is no stream of messages), and the host's bus against a fake
// agent on a Unix socket (each port hears the other nodes' frames its filters take, in order;
// the firmware's control and telemetry; a closed tunnel named as such).
#include <random>
#include <sys/socket.h>
#include <sys/un.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>

#include "hil/tunnel/fd_channel.h"
#include "hil/tunnel/shared_memory_channel.h"
#include "hil/tunnel/tunnel_bus.h"
#include "hil/tunnel/tunnel_link.h"
#include "hil/tunnel/tunnel_protocol.h"
#ifdef EP_HAVE_DDS
#include "hil/tunnel/tunnel_telemetry.h"
#endif
#include "host/common/input_error.h"
#include "tests/support/temporary_directory.h"

namespace ep::hil::tunnel {
namespace {

TEST(TunnelProtocol, MessagesSplitAnywhereComeBackWhole) {
  std::mt19937 random(7);
  for (int round = 0; round < 200; ++round) {
    std::vector<Message> sent;
    std::string stream;
    const int count = 1 + int(random() % 20);
    for (int index = 0; index < count; ++index) {
      WireFrame frame;
      frame.can_id = std::uint32_t(random());
      frame.size = std::uint8_t(random() % 9);
      for (auto& byte : frame.data) byte = std::uint8_t(random());
      Message message = index % 3 == 0
                            ? frame_message(frame)
                            : Message{MessageType::telemetry, std::string(random() % 300, 'x')};
      stream += encode(message);
      sent.push_back(std::move(message));
    }
    MessageReader reader;
    std::vector<Message> received;
    std::size_t at = 0;
    while (at < stream.size()) {
      const std::size_t piece = std::min<std::size_t>(1 + random() % 40, stream.size() - at);
      reader.append(std::string_view(stream).substr(at, piece));
      at += piece;
      Message message;
      std::string error;
      while (reader.next(message, error) == MessageReader::Result::message)
        received.push_back(message);
      ASSERT_TRUE(error.empty()) << error;
    }
    ASSERT_EQ(received.size(), sent.size());
    for (std::size_t index = 0; index < sent.size(); ++index) {
      EXPECT_EQ(received[index].type, sent[index].type);
      EXPECT_EQ(received[index].payload, sent[index].payload);
    }
  }
}

TEST(TunnelProtocol, AFrameKeepsItsIdWordLengthAndDataAndABadStreamIsNamed) {
  WireFrame frame;
  frame.can_id = 0x80000123u;  // an extended-frame flag stays in the id word
  frame.size = 3;
  frame.data = {1, 2, 3, 4, 5, 6, 7, 8};
  const std::optional<WireFrame> back = read_frame(frame_message(frame).payload);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->can_id, frame.can_id);
  EXPECT_EQ(back->size, 3);
  EXPECT_EQ(back->data, frame.data);
  EXPECT_FALSE(read_frame("short"));
  std::string oversized = frame_message(frame).payload;
  oversized[4] = 9;
  EXPECT_FALSE(read_frame(oversized));

  MessageReader unknown;
  unknown.append(std::string("\x42\0\0\0\0", 5));
  Message message;
  std::string error;
  EXPECT_EQ(unknown.next(message, error), MessageReader::Result::bad);
  EXPECT_NE(error.find("unknown message type 66"), std::string::npos);
  MessageReader huge;
  huge.append(std::string("\x01\xff\xff\xff\x7f", 5));
  EXPECT_EQ(huge.next(message, error), MessageReader::Result::bad);
  EXPECT_NE(error.find("bytes (at most"), std::string::npos);
  EXPECT_EQ(read_strings(strings_payload(std::vector<std::string>{"vcan3", "", "a b"})),
            (std::vector<std::string>{"vcan3", "", "a b"}));
}

// A fake agent: listens on a Unix socket, says ready, then runs `script` on its end.
class FakeAgent {
 public:
  template <typename Script>
  FakeAgent(const std::filesystem::path& path, Script script) {
    listener_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strcpy(address.sun_path, path.c_str());
    ::bind(listener_, reinterpret_cast<const sockaddr*>(&address), sizeof address);
    ::listen(listener_, 1);
    thread_ = std::thread([this, script] {
      const int fd = ::accept(listener_, nullptr, nullptr);
      TunnelLink link(std::make_unique<FdChannel>(fd));
      link.send({MessageType::ready, ""});
      script(link);
    });
  }
  ~FakeAgent() {
    thread_.join();
    ::close(listener_);
  }

 private:
  int listener_ = -1;
  std::thread thread_;
};

std::vector<Message> read_messages(TunnelLink& link, std::size_t count) {
  std::vector<Message> messages;
  for (int attempt = 0; attempt < 200 && messages.size() < count; ++attempt) {
    link.receive(messages, 20);
  }
  return messages;
}

can::Frame frame_on(std::uint32_t id, std::uint8_t first) {
  const std::uint8_t bytes[] = {first, 2};
  return can::make_frame(id, bytes);
}

TEST(TunnelBus, EachPortHearsTheOtherNodesFramesItsFiltersTakeInOrder) {
  test::TemporaryDirectory directory;
  const auto socket = directory.path() / "agent.sock";
  std::vector<Message> at_agent;
  FakeAgent agent(socket, [&](TunnelLink& link) {
    at_agent = read_messages(link, 3);
    // The firmware's frames: two commands and one on another id.
    for (const auto& [id, first] : {std::pair{1u, 10}, {0x7FFu, 11}, {2u, 12}}) {
      WireFrame wire;
      wire.can_id = id;
      wire.size = 2;
      wire.data = {std::uint8_t(first), 2};
      link.queue(frame_message(wire));
    }
    WireFrame extended;
    extended.can_id = 0x80000001u;  // not a classic frame: no port reads it
    link.queue(frame_message(extended));
    link.flush();
    read_messages(link, 1);  // the quit
  });
  TunnelBus bus(socket, "vcan3", 10.0);
  const can::IdFilter commands[] = {{1, 0x7FF}, {2, 0x7FF}};
  can::SocketOptions plant_options;
  plant_options.filters = commands;
  const std::unique_ptr<BusPort> plant = bus.open_port(plant_options);
  can::SocketOptions rogue_options;
  rogue_options.receive_nothing = true;
  const std::unique_ptr<BusPort> rogue = bus.open_port(rogue_options);

  ASSERT_TRUE(plant->send(frame_on(0x80, 1)));  // SYNC: to the guest only
  ASSERT_TRUE(rogue->send(frame_on(2, 99)));    // the second node's command: the plant hears it
  ASSERT_TRUE(rogue->send(frame_on(0x123, 5)));
  can::Frame frame;
  ASSERT_EQ(plant->receive(frame), can::ReceiveStatus::frame);
  EXPECT_EQ(frame.id, 2u);
  EXPECT_EQ(frame.data[0], 99);
  std::vector<std::uint8_t> firsts;
  while (firsts.size() < 2 && plant->wait_readable(2000)) {
    while (plant->receive(frame) == can::ReceiveStatus::frame) firsts.push_back(frame.data[0]);
  }
  EXPECT_EQ(firsts, (std::vector<std::uint8_t>{10, 12}));
  EXPECT_EQ(rogue->receive(frame), can::ReceiveStatus::none);
  ASSERT_EQ(at_agent.size(), 3u);
  EXPECT_EQ(read_frame(at_agent[0].payload)->can_id, 0x80u);
  EXPECT_EQ(read_frame(at_agent[1].payload)->data[0], 99);
  EXPECT_EQ(read_frame(at_agent[2].payload)->can_id, 0x123u);
}

TEST(TunnelBus, CarriesTheFirmwaresControlAndTelemetry) {
  test::TemporaryDirectory directory;
  const auto socket = directory.path() / "agent.sock";
  std::vector<std::string> start;
  FakeAgent agent(socket, [&](TunnelLink& link) {
    const std::vector<Message> messages = read_messages(link, 2);
    start = read_strings(messages.at(0).payload);
    EXPECT_EQ(messages.at(1).type, MessageType::signal);
    EXPECT_EQ(messages.at(1).payload, "15");
    link.send({MessageType::matched, "1"});
    link.send({MessageType::telemetry, "{\"tick\": 1}"});
    link.send({MessageType::exited, "0"});
    read_messages(link, 1);
  });
  TunnelBus bus(socket, "vcan4", 10.0);
  ASSERT_TRUE(bus.start_firmware("/opt/ep-firmware", {"--can", "vcan4"}, "/tmp/fw.log", 42));
  ASSERT_TRUE(bus.signal_firmware(15));
  const std::optional<std::string> sample = bus.next_telemetry(5000);
  ASSERT_TRUE(sample);
  EXPECT_EQ(*sample, "{\"tick\": 1}");
  EXPECT_EQ(bus.matched_writers(), 1);
  for (int attempt = 0; attempt < 100 && !bus.firmware_exit_status(); ++attempt) bus.pump(20);
  EXPECT_EQ(bus.firmware_exit_status(), 0);
  EXPECT_EQ(start, (std::vector<std::string>{"vcan4", "42", "/tmp/fw.log", "/opt/ep-firmware",
                                             "--can", "vcan4"}));
}

TEST(TunnelBus, ATunnelThatClosesEndsEveryPortWithItsCause) {
  test::TemporaryDirectory directory;
  const auto socket = directory.path() / "agent.sock";
  FakeAgent agent(socket, [](TunnelLink&) {});  // says ready, then goes away
  TunnelBus bus(socket, "vcan5", 10.0);
  const std::unique_ptr<BusPort> plant = bus.open_port({});
  can::Frame frame;
  can::ReceiveStatus status = can::ReceiveStatus::none;
  for (int attempt = 0; attempt < 100 && status != can::ReceiveStatus::error; ++attempt) {
    plant->wait_readable(20);
    status = plant->receive(frame);
  }
  EXPECT_EQ(status, can::ReceiveStatus::error);
  EXPECT_NE(plant->failure().find("the tunnel to the VM closed by the other end"),
            std::string::npos)
      << plant->failure();
  EXPECT_FALSE(plant->send(frame_on(1, 1)));
}

// Both sides of the shared memory in one process, on one file: bytes cross both ways in order,
// more than a ring holds included, and a side that leaves is seen.
TEST(SharedMemoryChannel, CarriesBytesBothWaysAndSeesTheOtherSideLeave) {
  test::TemporaryDirectory directory;
  const std::filesystem::path file = directory.path() / "shared";
  std::filesystem::resize_file(directory.write("shared", ""), kSharedMemoryBytes);
  std::string error;
  void* host_memory = map_shared_memory_file(file.string(), error);
  void* guest_memory = map_shared_memory_file(file.string(), error);
  ASSERT_TRUE(host_memory && guest_memory) << error;
  auto host = std::make_unique<SharedMemoryChannel>(host_memory, Side::host);
  auto guest = std::make_unique<SharedMemoryChannel>(guest_memory, Side::guest);
  EXPECT_TRUE(host->peer_present());
  std::mt19937 random(3);
  std::string sent(3 * kSharedMemoryBytes / 4, '\0');  // more than one ring: the reader drains
  for (char& byte : sent) byte = char(random());
  std::string received;
  std::thread reader([&] {
    char buffer[4096];
    while (received.size() < sent.size()) {
      const long count = guest->read_some(buffer, sizeof buffer);
      if (count < 0) return;
      received.append(buffer, std::size_t(count));
      guest->beat();
    }
  });
  ASSERT_TRUE(host->write_all(sent));
  reader.join();
  EXPECT_EQ(received, sent);
  ASSERT_TRUE(guest->write_all("reply"));
  host->wait_readable(1000);
  char buffer[16];
  EXPECT_EQ(host->read_some(buffer, sizeof buffer), 5);
  EXPECT_EQ(std::string(buffer, 5), "reply");
  guest.reset();  // the guest leaves
  EXPECT_EQ(host->read_some(buffer, sizeof buffer), -1);
  EXPECT_EQ(host->error(), "closed by the other end");
  host.reset();
  unmap_shared_memory(host_memory);
  unmap_shared_memory(guest_memory);
}

#ifdef EP_HAVE_DDS
// A telemetry sample crosses as JSON and comes back field for field, every float exactly.
TEST(TunnelTelemetry, ASampleComesBackExactlyAndABadOneIsNamed) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> value(-100.0f, 100.0f);
  for (int round = 0; round < 500; ++round) {
    telemetry::TelemetryRecord record;
    record.stamp_ns = std::int64_t(random()) << 20;
    record.tick = random();
    record.state = std::uint8_t(random() % 4);
    record.state_name = "RUN";
    record.safe_cause = std::uint8_t(random() % 9);
    record.safe_cause_name = "none";
    record.mode_name = round % 2 ? "control" : "calibrate";
    record.overruns = random();
    record.jitter_ns = std::int32_t(random() % 100000) - 50000;
    record.neuron_activation = value(random);
    record.saturated_joints = std::uint8_t(random() % 64);
    record.telemetry_dropped = random();
    record.not_believed = {std::uint32_t(random() % 9), 2, 3, 4, 5, std::uint32_t(round)};
    for (std::size_t joint = 0; joint < 6; ++joint) {
      record.angle_rad[joint] = value(random);
      record.velocity_rad_s[joint] = value(random);
      record.measured_torque_nm[joint] = value(random);
      record.commanded_torque_nm[joint] = value(random);
    }
    const telemetry::TelemetryRecord back = telemetry_from_json(telemetry_json(record));
    ASSERT_EQ(back.stamp_ns, record.stamp_ns);
    ASSERT_EQ(back.tick, record.tick);
    ASSERT_EQ(back.state_name, record.state_name);
    ASSERT_EQ(back.mode_name, record.mode_name);
    ASSERT_EQ(back.jitter_ns, record.jitter_ns);
    ASSERT_EQ(back.neuron_activation, record.neuron_activation);
    ASSERT_EQ(back.not_believed.foreign_commands, record.not_believed.foreign_commands);
    ASSERT_EQ(back.angle_rad, record.angle_rad);
    ASSERT_EQ(back.velocity_rad_s, record.velocity_rad_s);
    ASSERT_EQ(back.measured_torque_nm, record.measured_torque_nm);
    ASSERT_EQ(back.commanded_torque_nm, record.commanded_torque_nm);
  }
  EXPECT_THROW(telemetry_from_json("{\"tick\": 1}"), InputError);
  EXPECT_THROW(telemetry_from_json("not json"), InputError);
}
#endif

TEST(TunnelBus, NoAgentIsNamedWithinItsTimeout) {
  test::TemporaryDirectory directory;
  try {
    TunnelBus bus(directory.path() / "nobody.sock", "vcan0", 0.3);
    ADD_FAILURE() << "connected to nobody";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot connect to"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace ep::hil::tunnel

// `ep keygen --out DIR`: a new Ed25519 key pair for signing weights files.
#include <cstdio>
#include <filesystem>

#include "host/cli/commands.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/weights/signing.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("out", "DIR",
                "Folder for signing.key (secret, mode 0600) and signing.pub (created if missing)."),
};

constexpr CommandSpec kCommand{
    "keygen",
    "Usage: ep keygen --out DIR\n\n"
    "Creates an Ed25519 key pair: DIR/signing.key signs weights files (ep export --key),\n"
    "DIR/signing.pub goes to the robot, whose firmware then refuses unsigned or\n"
    "differently signed weights (ep inspect --key checks a file the same way). Existing\n"
    "keys are never overwritten.\n",
    kOptions,
    {},
    0,
    ""};

}  // namespace

int run_keygen(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::string& out = parsed.required("out", "DIR");
  make_output_folder("--out", out);
  const KeyPairFiles files = generate_key_pair(out);
  std::printf("secret key: %s (keep it private)\npublic key: %s\nfingerprint: %s\n",
              files.secret_key.string().c_str(), files.public_key.string().c_str(),
              key_fingerprint(read_public_key(files.public_key)).c_str());
  return 0;
}

}  // namespace ep::cli

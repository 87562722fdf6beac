// `ep keygen --out DIR`: a new Ed25519 key pair for signing weights files.
#include <cstdio>
#include <filesystem>

#include "host/cli/command_line.h"
#include "host/cli/commands.h"
#include "host/common/input_error.h"
#include "host/export/signing.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    {"out", "DIR", "Folder for signing.key (secret, mode 0600) and signing.pub (created if missing)."},
};

}  // namespace

int run_keygen(std::span<const std::string> arguments) {
  const ParsedCommandLine parsed = parse_command_line("keygen", arguments, kOptions, false);
  if (parsed.help) {
    std::printf(
        "Usage: ep keygen --out DIR\n\n"
        "Creates an Ed25519 key pair: DIR/signing.key signs weights files (ep export --key),\n"
        "DIR/signing.pub goes to the robot, whose firmware then refuses unsigned or\n"
        "differently signed weights (ep inspect --key checks a file the same way). Existing\n"
        "keys are never overwritten.\n\n%s",
        options_help(kOptions, false).c_str());
    return 0;
  }
  if (!parsed.positional.empty()) {
    throw InputError("ep keygen takes no positional arguments (see 'ep keygen --help')");
  }
  const std::string* out = parsed.value("out");
  if (!out) throw InputError("ep keygen needs --out DIR");
  std::error_code error;
  std::filesystem::create_directories(*out, error);
  if (error) throw InputError("cannot create '" + *out + "': " + error.message());
  const KeyPairFiles files = generate_key_pair(*out);
  std::printf("secret key: %s (keep it private)\npublic key: %s\nfingerprint: %s\n",
              files.secret_key.string().c_str(), files.public_key.string().c_str(),
              key_fingerprint(read_public_key(files.public_key)).c_str());
  return 0;
}

}  // namespace ep::cli

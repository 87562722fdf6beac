#!/usr/bin/env bash
# run_unit_in_tree.sh TREE [ignored...]
#
# Starts the ep-firmware installed in the Debian tree TREE the way its systemd unit does: the
# unit's EnvironmentFile (/etc/default/ep-firmware) read, its ExecStart line expanded with those
# settings and run inside the tree (chroot), as root. The deployment test gives this to ep-hil as
# the firmware program; the arguments ep-hil appends are ignored, since on a robot the settings
# file decides them. systemd runs the unit as a dynamic user with the capabilities it lists;
# here root stands in for those.
set -euo pipefail
# chroot and mount live in sbin, which the VM's PATH (and a non-login root shell's) may lack.
export PATH=$PATH:/usr/sbin:/sbin
tree=${1:?usage: run_unit_in_tree.sh TREE}
unit=$tree/usr/lib/systemd/system/ep-firmware.service
[ -f "$unit" ] || { echo "run_unit_in_tree.sh: $unit is missing (package not installed?)" >&2; exit 2; }
exec_start=$(sed -n 's/^ExecStart=//p' "$unit")
environment_file=$(sed -n 's/^EnvironmentFile=-\{0,1\}//p' "$unit")
[ -n "$exec_start" ] && [ -n "$environment_file" ] ||
  { echo "run_unit_in_tree.sh: $unit has no ExecStart or EnvironmentFile" >&2; exit 2; }
# KEY=VALUE lines, as systemd reads them; ${KEY} and $KEY expand as systemd expands them for
# values without spaces (one word each; $KEY would split at spaces, as in EP_OPTIONS).
set -a
# shellcheck source=/dev/null
. "$tree$environment_file"
set +a
echo "run_unit_in_tree.sh: chroot $tree $(eval "echo $exec_start")" >&2
eval "exec chroot \"\$tree\" $exec_start"

#!/usr/bin/env bash
# Checks the dependency rule of docs/design.md section 4 on every project #include:
#   shared <- host, shared <- firmware/core <- firmware/linux, shared + host's simulation <- hil.
# shared/ includes only shared/ (and system headers); firmware/ never includes host/ or hil/;
# host/ never includes firmware/ or hil/; firmware/core never includes firmware/linux; host/
# folders include only the folders below them; hil/ includes only the host's simulation.
set -u
root=${1:?usage: check_dependency_rule.sh SOURCE_DIR}
cd "$root" || exit 2
status=0

check() {  # check DIR FORBIDDEN_PREFIX_REGEX WHY
  local dir=$1 forbidden=$2 why=$3
  [ -d "$dir" ] || return 0
  local hits
  hits=$(grep -rnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"($forbidden)" "$dir" \
           --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.cc' || true)
  if [ -n "$hits" ]; then
    echo "dependency rule broken: $why"
    echo "$hits"
    status=1
  fi
}

check shared 'host/|firmware/|hil/|models/|tests/' "shared/ depends on the C++ standard library only"
check firmware 'host/|hil/' "firmware never depends on the host or the HIL harness"
check firmware/core 'firmware/linux/' "firmware/core is portable: no Linux target code"
check host 'firmware/|hil/' "host/ depends on shared/ only"
check hil 'firmware/' "hil/ plays the robot; it runs the firmware as a program, never links it"

# Between host/ folders: each may include only the folders below it (host/CMakeLists.txt links
# the same way), and hil/ only the host's simulation and what it stands on, the weights-file
# reader and the telemetry reader.
declare -A allowed=(
  [common]=""
  [config]="common"
  [control]="common config"
  [design]="common config control"
  [sim]="common config control design"
  [optimize]="common"
  [train]="common config control design sim optimize"
  [experiment]="common config control design sim optimize train"
  [report]="common config control design sim optimize train experiment identify"
  [weights]="common"
  [export]="common config control design sim weights"
  [export_checks]="common config control design sim optimize train experiment report weights export"
  [retune]="common config control design sim optimize train weights export"
  [render]="common config control design sim optimize train experiment report"
  [telemetry]="common"
  [identify]="common config control design sim weights"
  [cli]="common config control design sim optimize train experiment report weights export export_checks retune render telemetry identify"
)
check_folders() {  # check_folders DIR ALLOWED_FOLDERS WHO
  local dir=$1 permitted=" $2 " who=$3 line file target
  [ -d "$dir" ] || return 0
  while IFS= read -r line; do
    file=${line%%:*}
    target=$(sed -E 's|.*#[[:space:]]*include[[:space:]]*"host/([a-z_]+)/.*|\1|' <<< "$line")
    if [[ "$permitted" != *" $target "* ]]; then
      echo "dependency rule broken: $who may not include host/$target/ ($file)"
      echo "$line"
      status=1
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"host/' "$dir" \
             --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.cc' || true)
}
for folder in host/*/; do
  folder=$(basename "$folder")
  if [ -z "${allowed[$folder]+set}" ]; then
    echo "dependency rule broken: host/$folder/ has no place in the layering (add it to $0)"
    status=1
    continue
  fi
  check_folders "host/$folder" "$folder ${allowed[$folder]}" "host/$folder/"
done
check_folders hil "common config control design sim weights telemetry identify" "hil/"

# shared/ and firmware/core must not reach for MuJoCo, Eigen, JSON or OS headers; the two
# exceptions are the CAN socket (shared/can/) and the telemetry topics' Fast DDS policy
# (shared/telemetry/telemetry_qos.h, Fast DDS headers only).
hits=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<(mujoco|Eigen|nlohmann|fastdds|fastrtps|unistd|pthread|sys/)' \
         shared firmware/core --include='*.h' --include='*.cpp' 2>/dev/null \
       | grep -v '^shared/can/' \
       | grep -vE '^shared/telemetry/telemetry_qos\.h:[0-9]+:[[:space:]]*#[[:space:]]*include[[:space:]]*<fastdds/' || true)
if [ -n "$hits" ]; then
  echo "dependency rule broken: shared/ and firmware/core use the standard library only"
  echo "$hits"
  status=1
fi

[ $status -eq 0 ] && echo "dependency rule holds"
exit $status

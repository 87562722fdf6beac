#!/usr/bin/env bash
# Checks DESIGN.md section 4's dependency rule on every project #include:
#   shared <- host, shared <- firmware/core <- firmware/linux, shared + host's simulation <- hil.
# shared/ includes only shared/ (and system headers); firmware/ never includes host/ or hil/;
# host/ never includes firmware/ or hil/; firmware/core never includes firmware/linux.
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

# shared/ and firmware/core must not reach for MuJoCo, Eigen, JSON or OS headers.
hits=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<(mujoco|Eigen|nlohmann|fastdds|fastrtps|unistd|pthread|sys/)' \
         shared firmware/core --include='*.h' --include='*.cpp' 2>/dev/null \
       | grep -v '^shared/can/' || true)
if [ -n "$hits" ]; then
  echo "dependency rule broken: shared/ and firmware/core use the standard library only"
  echo "$hits"
  status=1
fi

[ $status -eq 0 ] && echo "dependency rule holds"
exit $status

# Sourced by scripts/setup.sh and scripts/test.sh: install_packages MODE PKG... installs the Debian packages that
# are missing (as root). Not root: MODE=required stops with the apt-get command to run; MODE=optional prints a
# note and returns 1 (the caller goes on without them).
install_packages() {
  local mode=$1
  shift
  local missing="" p
  for p in "$@"; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
  [ -z "$missing" ] && return 0
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
    return 0
  fi
  if [ "$mode" = required ]; then
    echo "missing Debian packages:$missing (run as root or: sudo apt-get install$missing)" >&2
    exit 1
  fi
  echo "note: going on without:$missing (sudo apt-get install$missing)" >&2
  return 1
}

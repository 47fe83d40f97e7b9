# Helpers the scripts in scripts/ share; source it (. scripts/lib.sh), do not run it.
# Every message goes to stderr, prefixed "keybake: ".

# step TEXT: says what the script is doing now.
step() { echo "keybake: $*" >&2; }

# die WHAT [HINT...]: says what failed ("keybake: error: WHAT"), then each HINT on a line of
# its own (what to do about it), and exits 1.
die() {
  echo "keybake: error: $1" >&2
  shift
  local line
  for line in "$@"; do echo "keybake: $line" >&2; done
  exit 1
}

# new_log NAME: creates an empty log file and prints its path. Callers remove it when the
# step succeeds and name it in the error when it fails.
new_log() { mktemp "${TMPDIR:-/tmp}/keybake-$1.XXXXXX.log"; }

# show_log LOG [LINES]: the last LINES (default 30) lines of LOG on stderr, indented.
show_log() {
  echo "keybake: ---- last lines of $1 ----" >&2
  tail -n "${2:-30}" "$1" | sed 's/^/  /' >&2
  echo "keybake: ----" >&2
}

# missing_packages PKG...: prints each PKG that dpkg does not list as installed.
missing_packages() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

# apt_install WHAT PKG...: installs PKG (packages known to be missing) with apt-get, as root
# or through sudo; WHAT says what they are for. Prints nothing when no PKG is given. On a
# failure it shows apt-get's output, what failed and what to do, and exits 1.
apt_install() {
  local what=$1
  shift
  [ $# -gt 0 ] || return 0
  command -v apt-get >/dev/null 2>&1 ||
    die "apt-get was not found, so $what cannot be installed: $*" \
        "these scripts install Debian 12 packages; elsewhere install the equivalents by hand"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 ||
      die "installing $what ($*) needs root, and sudo is not installed" \
          "run $0 as root, or install sudo"
    sudo=(sudo)
  fi
  step "installing $what: $*"
  local log rc=0
  log=$(new_log apt)
  "${sudo[@]}" apt-get update -q >"$log" 2>&1 || rc=$?
  if [ "$rc" -ne 0 ]; then
    show_log "$log"
    die "apt-get update failed (exit $rc; full log: $log)" \
        "check the network and the apt sources (/etc/apt/sources.list*), then re-run $0"
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    -o DPkg::Lock::Timeout=120 "$@" >>"$log" 2>&1 || rc=$?
  if [ "$rc" -ne 0 ]; then
    show_log "$log"
    local hint="see apt-get's output above, fix what it names and re-run $0"
    # apt-get update only warns when the mirror cannot be reached: look for that first.
    if grep -qE "Failed to fetch|Could not resolve|Temporary failure resolving|Connection failed|Network is unreachable" "$log"; then
      hint="the Debian mirror could not be reached: check the network and the apt sources (/etc/apt/sources.list*), then re-run $0"
    elif grep -qE "Unable to locate package|has no installation candidate" "$log"; then
      hint="apt-get does not know a package: these are Debian 12 (bookworm) packages; on Debian 12 check that 'apt-get update' reached the mirror, then re-run $0"
    elif grep -qE "Could not get lock|dpkg was interrupted" "$log"; then
      hint="another apt/dpkg is running or was interrupted: wait for it (or run 'dpkg --configure -a'), then re-run $0"
    fi
    die "apt-get install failed (exit $rc; full log: $log): $*" "$hint"
  fi
  rm -f "$log"
}

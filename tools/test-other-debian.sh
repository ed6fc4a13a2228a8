#!/usr/bin/env bash
# `make test-other-debian`: builds envmap and runs its whole test suite (`make test`: ctest, then
# pytest) inside a chroot of the Debian release the host is not running (13 "trixie" on a 12
# "bookworm" host, 12 on a 13 host), from a fresh clone of this checkout's HEAD.
#
# - The chroot comes from `debootstrap`, from the archive the host's own apt uses (read from its
#   apt sources), and is cached bare between runs (ENVMAP_CHROOT_CACHE, default
#   /var/cache/envmap-chroot); it is rebuilt when missing or broken. Each run works in a fresh
#   copy of it, so no run sees what another installed; downloaded .deb files and pip wheels are
#   cached beside it.
# - /proc, /sys and /dev are bind-mounted into the copy and always unmounted again, also on
#   failure or Ctrl-C; the copy is then removed (ENVMAP_CHROOT_KEEP=1 keeps it for a look).
# - Needs root (debootstrap, mount, chroot).
set -euo pipefail

die() { echo "test-other-debian: $*" >&2; exit 2; }

[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, mount and chroot); run it as root, e.g. 'sudo make test-other-debian'"
repo="$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)"

# ---- which release, from which archive ----
# shellcheck disable=SC1091
host_codename="$(. /etc/os-release && echo "${VERSION_CODENAME:-}")"
case "$host_codename" in
  bookworm) other=trixie ;;
  trixie) other=bookworm ;;
  *) die "the host runs '${host_codename:-unknown}'; this target knows Debian 12 (bookworm) and 13 (trixie)" ;;
esac

# The first URI of the host's apt sources that serves "<suite>" with the main component, from
# deb822 files (*.sources) and one-line lists (*.list) alike.
apt_uri_for_suite() {
  local suite="$1" f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v want="$suite" '
      function flush() { if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " want " ") && uris != "" && enabled != "no") { split(uris, u, " "); print u[1]; found = 1; exit } types = suites = uris = ""; enabled = "" }
      /^[ \t]*#/ { next }
      /^[ \t]*$/ { flush(); next }
      tolower($1) == "types:" { $1 = ""; types = $0 }
      tolower($1) == "suites:" { $1 = ""; suites = $0 }
      tolower($1) == "uris:" { $1 = ""; uris = $0; sub(/^ +/, "", uris) }
      tolower($1) == "enabled:" { enabled = tolower($2) }
      END { if (!found) flush() }' "$f"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk -v want="$suite" '$1 == "deb" { i = 2; if ($i ~ /^\[/) { while ($i !~ /\]$/) i++; i++ } if ($(i + 1) == want) { print $i; exit } }' "$f"
  done
}
mirror="$(apt_uri_for_suite "$host_codename" | head -n 1)"
security="$(apt_uri_for_suite "$host_codename-security" | head -n 1)"
[ -n "$mirror" ] || die "found no Debian archive for '$host_codename' in /etc/apt/sources.list or /etc/apt/sources.list.d/"

cache="${ENVMAP_CHROOT_CACHE:-/var/cache/envmap-chroot}/$other"
bare="$cache/bare"
work="$cache/run.$$"
mkdir -p "$cache/apt-archives" "$cache/pip-cache"

# ---- the bare chroot: cached, rebuilt when missing or broken ----
bare_is_sound() {
  [ -f "$bare/.envmap-bare-ok" ] && chroot "$bare" /usr/bin/env true 2>/dev/null &&
    chroot "$bare" dpkg-query -W -f='${Status}' apt 2>/dev/null | grep -q "install ok installed"
}
if ! bare_is_sound; then
  if ! command -v debootstrap >/dev/null 2>&1; then
    echo "test-other-debian: installing debootstrap"
    DEBIAN_FRONTEND=noninteractive apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
  fi
  echo "test-other-debian: building a bare Debian '$other' chroot in $bare (once; cached)"
  rm -rf "$bare" "$bare.tmp"
  debootstrap --variant=minbase --include=ca-certificates "$other" "$bare.tmp" "$mirror" \
    > "$cache/debootstrap.log" 2>&1 || { tail -n 30 "$cache/debootstrap.log" >&2; die "debootstrap failed (log: $cache/debootstrap.log)"; }
  {
    echo "deb $mirror $other main"
    echo "deb $mirror $other-updates main"
    [ -z "$security" ] || echo "deb $security $other-security main"
  } > "$bare.tmp/etc/apt/sources.list"
  rm -f "$bare.tmp/var/cache/apt/archives/"*.deb
  touch "$bare.tmp/.envmap-bare-ok"
  mv "$bare.tmp" "$bare"
fi

# ---- a fresh copy for this run, with mounts that are always undone ----
mounted=()
cleanup() {
  local status=$? i
  trap - EXIT INT TERM
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount -R "${mounted[i]}" 2>/dev/null || umount -R -l "${mounted[i]}" 2>/dev/null || true
  done
  if [ "${ENVMAP_CHROOT_KEEP:-0}" = 1 ]; then
    echo "test-other-debian: kept $work"
  elif [ -d "$work" ]; then
    # Never remove through a mount that failed to come off.
    if findmnt -rn -o TARGET | grep -q "^$work/"; then
      echo "test-other-debian: $work still has mounts; left in place" >&2
    else
      rm -rf "$work"
    fi
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

bind() {  # bind SRC DEST [ro]
  mkdir -p "$2"
  mount --rbind "$1" "$2"
  mount --make-rslave "$2"
  mounted+=("$2")
  [ "${3:-}" != ro ] || mount -o remount,bind,ro "$2" 2>/dev/null || true
}

echo "test-other-debian: host Debian $(cat /etc/debian_version) ($host_codename); testing in Debian '$other' from $mirror"
cp -a "$bare" "$work"
root="$work"
mkdir -p "$root/proc"
mount -t proc proc "$root/proc"; mounted+=("$root/proc")
bind /sys "$root/sys" ro
bind /dev "$root/dev"
bind "$cache/apt-archives" "$root/var/cache/apt/archives"
bind "$cache/pip-cache" "$root/root/.cache/pip"
cp /etc/resolv.conf "$root/etc/resolv.conf"
cp /etc/hosts "$root/etc/hosts" 2>/dev/null || true

# pip reaches the package index as the host's does: the host's pip configuration files and the
# host's CA bundle (which may hold a proxy's certificate the chroot's own bundle lacks).
for f in /etc/pip.conf /etc/xdg/pip/pip.conf /etc/xdg/pip/constraints.txt "$HOME/.config/pip/pip.conf" "$HOME/.pip/pip.conf"; do
  if [ -f "$f" ]; then
    dest="$root${f/#$HOME//root}"
    mkdir -p "$(dirname "$dest")"
    cp "$f" "$dest"
  fi
done
host_ca=/etc/ssl/certs/ca-certificates.crt
ca_env=()
if [ -f "$host_ca" ]; then
  cp "$host_ca" "$root/etc/envmap-host-ca.crt"
  ca_env=(PIP_CERT=/etc/envmap-host-ca.crt SSL_CERT_FILE=/etc/envmap-host-ca.crt REQUESTS_CA_BUNDLE=/etc/envmap-host-ca.crt)
fi
pip_env=()
while IFS= read -r line; do
  case "$line" in PIP_CERT=*) ;; PIP_*=*) pip_env+=("$line") ;; esac
done < <(env)

git clone -q --no-hardlinks "$repo" "$root/src/envmap"
if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
  echo "test-other-debian: note: uncommitted changes in $repo are not part of the clone tested here"
fi

# The README's `make test`, then the versions it ran with.
chroot "$root" /usr/bin/env -i \
  HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
  TERM=dumb CI="${CI:-}" ENVMAP_WERROR="${ENVMAP_WERROR:-OFF}" DEBIAN_FRONTEND=noninteractive "${pip_env[@]}" "${ca_env[@]}" \
  /bin/bash -c 'set -euo pipefail; apt-get update -qq; apt-get install -y -qq --no-install-recommends make >/dev/null; cd /src/envmap && make test && bash third_party/print-versions.sh'
echo "test-other-debian: make test passed in Debian '$other'"

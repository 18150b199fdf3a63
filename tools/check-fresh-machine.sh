#!/usr/bin/env bash
# Proves the README's promise on a brand-new machine: in a minimal Debian 12 chroot
# (debootstrap --variant=minbase bookworm: no compiler, no Qt, no git), the README's test command
# ("Build and run every test:" in README.md, run exactly as written there, as root, from the
# checkout) must succeed. Then, unless --no-gui, the GUI built there must open a window on an X
# display (Xvfb, installed in the chroot for this check only, not by tools/install-deps.sh).
#
# What is tested is the COMMITTED HEAD of the repository this script lives in: the host clones it
# (git is not in minbase) into the chroot. Uncommitted changes in the work tree are NOT tested;
# commit first.
#
# Usage, as root, with network access to deb.debian.org:
#   tools/check-fresh-machine.sh [--no-gui] [--rebuild-cache] [--keep]
#     --no-gui         skip the Xvfb window check
#     --rebuild-cache  debootstrap again even if the cached chroot tarball exists
#     --keep           leave the chroot directory for inspection (the next run removes it)
# Environment (defaults in brackets):
#   HS_FRESH_CACHE   [/var/cache/hydroservo-fresh] pristine chroot tarball, downloaded .debs, lock
#   HS_FRESH_WORK    [/var/tmp] where the throw-away chroot directory is made
#   HS_FRESH_CCACHE  [the host's ccache folder, else $HS_FRESH_CACHE/ccache] the compiler cache
#                    bound into the chroot (shared with the host's builds)
#   HS_FRESH_TMPFS   [auto] yes/no: the chroot on a tmpfs (auto: when 10 GB of memory are available)
#   HS_FRESH_MIRROR  [http://deb.debian.org/debian]
#   HS_FRESH_SECURITY_MIRROR [http://deb.debian.org/debian-security]
#
# Phases and their times are printed. The first run debootstraps (a few minutes) and caches the
# pristine chroot as a tarball; later runs untar it into a fresh directory (seconds). The .deb files
# apt downloads are kept in the cache too (bind-mounted on the chroot's /var/cache/apt/archives):
# every package is still installed from scratch, only the download is saved.
# Everything mounted is unmounted and the chroot removed on exit, failure or Ctrl+C; mounts and
# directories left by an earlier run that was killed are cleaned up at the start.
set -euo pipefail

readonly SUITE=bookworm
readonly MIRROR=${HS_FRESH_MIRROR:-http://deb.debian.org/debian}
readonly SECURITY_MIRROR=${HS_FRESH_SECURITY_MIRROR:-http://deb.debian.org/debian-security}
readonly CACHE=${HS_FRESH_CACHE:-/var/cache/hydroservo-fresh}
readonly WORKBASE=${HS_FRESH_WORK:-/var/tmp}
readonly RUN_PREFIX=hydroservo-fresh-run.
readonly CLONE_IN_CHROOT=/root/hydroservo
# The host's ccache folder (its own setting, or ccache's default), else one in the cache.
ccache_dir=${HS_FRESH_CCACHE:-$(ccache -k cache_dir 2>/dev/null || true)}
readonly ccache_dir=${ccache_dir:-${HS_FRESH_CACHE:-/var/cache/hydroservo-fresh}/ccache}

gui_check=1 rebuild=0 keep=0 t_start=$SECONDS
for arg in "$@"; do
  case $arg in
    --no-gui) gui_check=0 ;;
    --rebuild-cache) rebuild=1 ;;
    --keep) keep=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "check-fresh-machine: unknown option '$arg' (--help lists them)" >&2; exit 2 ;;
  esac
done

# The compiler cache's hits and misses so far (direct + preprocessed hits, misses), and since then.
ccache_counts() {
  CCACHE_DIR=$ccache_dir ccache --print-stats 2>/dev/null | awk '
    $1 == "direct_cache_hit" || $1 == "preprocessed_cache_hit" { h += $2 } $1 == "cache_miss" { m = $2 }
    END { print h + 0, m + 0 }' || echo "0 0"
}
ccache_delta() {
  local now; now=$(ccache_counts)
  set -- $ccache_before $now
  [ $(( $3 - $1 + $4 - $2 )) -gt 0 ] && printf ' (ccache: %d hits, %d misses)' $(( $3 - $1 )) $(( $4 - $2 ))
  return 0
}
say() { printf '[fresh %s] %s\n' "$(date +%H:%M:%S)" "$*"; }
die() { printf '\ncheck-fresh-machine: FAILED: %s\n' "$*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "run as root (debootstrap, chroot and mount need it)"
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
command -v git >/dev/null || die "git is needed on the host to clone $repo"
head=$(git -C "$repo" rev-parse --verify HEAD) || die "$repo is not a git checkout with a commit"
arch=$(dpkg --print-architecture)
tarball=$CACHE/debian-$SUITE-minbase-$arch.tar
mkdir -p "$CACHE" "$CACHE/apt-archives/partial" "$WORKBASE"

# One check at a time: another run would share the cache, and its chroot would look stale.
exec 9>"$CACHE/lock"
flock -n 9 || die "another check-fresh-machine.sh is running (lock $CACHE/lock)"

# --- mounts and clean-up -----------------------------------------------------------------------
# Mount points at or below $1 ("inside": strictly below), deepest first (/proc/self/mountinfo).
mounts_below() {
  awk -v d="$1" -v inside="${2:-}" '{ p = $5; gsub(/\\040/, " ", p)
    if ((p == d && inside == "") || index(p, d "/") == 1) print p }' /proc/self/mountinfo | sort -r
}
# Kills what still runs inside the chroot $1 (after Ctrl+C, Xvfb, ...) and waits until it is gone.
pids_inside() {
  local p
  for p in /proc/[0-9]*; do [[ $p/root -ef $1 ]] && echo "${p#/proc/}"; done
  return 0
}
kill_inside() {
  local pids _
  for _ in $(seq 50); do
    pids=$(pids_inside "$1")
    [ -z "$pids" ] && return 0
    kill -9 $pids 2>/dev/null || true
    sleep 0.1
  done
}
# Unmounts everything at or below $1 (with "inside": only below it).
unmount_all() {
  local m _
  for _ in 1 2 3; do
    [ -z "$(mounts_below "$1" "${2:-}")" ] && return 0
    for m in $(mounts_below "$1" "${2:-}"); do umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true; done
  done
  [ -z "$(mounts_below "$1" "${2:-}")" ]
}
# Removes a chroot directory, never while anything is mounted below it (a bound /dev!).
remove_root() {
  kill_inside "$1"
  if ! unmount_all "$1"; then
    echo "check-fresh-machine: could not unmount everything below $1, left in place:" >&2
    mounts_below "$1" >&2
    return 1
  fi
  rm -rf --one-file-system "$1"
}

# Leftovers of a run that was killed (kill -9, power loss): we hold the lock, so they are stale.
for stale in "$WORKBASE/$RUN_PREFIX"*; do
  [ -e "$stale" ] || continue
  say "removing the leftover of an earlier run: $stale"
  remove_root "$stale" || die "cannot clean up $stale"
done
rm -f "$CACHE"/*.tar.tmp.*

# The chroot lives on a tmpfs when there is memory to spare (it peaks near 2.5 GB): dpkg's many
# small files, the build and the clean-up are much faster there than on a disk.
case ${HS_FRESH_TMPFS:-auto} in
  yes) use_tmpfs=1 ;;
  no) use_tmpfs=0 ;;
  *) avail_kb=$(awk '/^MemAvailable:/ { print $2 }' /proc/meminfo)
     if [ "${avail_kb:-0}" -ge $((10 * 1024 * 1024)) ]; then use_tmpfs=1; else use_tmpfs=0; fi ;;
esac
make_root() {
  mkdir -p "$root"
  if [ "$use_tmpfs" -eq 1 ]; then mount -t tmpfs -o size=8g,mode=755 hydroservo-fresh "$root"; fi
}
root=$(mktemp -d "$WORKBASE/${RUN_PREFIX}XXXXXX")
xvfb_pid=
cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  set +e
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null
  local t_clean=$SECONDS
  if [ "$keep" -eq 1 ]; then
    kill_inside "$root"; unmount_all "$root" inside
    if [ "$use_tmpfs" -eq 1 ]; then say "kept the chroot: $root (a tmpfs, still mounted; the next run removes it)"
    else say "kept the chroot (unmounted): $root"; fi
  else
    remove_root "$root" || rc=1
    say "phase clean-up (unmount, remove the chroot): $((SECONDS - t_clean)) s"
  fi
  rm -f "$root.debootstrap.log" "$tarball.tmp.$$"
  if [ "$rc" -eq 0 ]; then say "PASSED (total $((SECONDS - t_start)) s)"; else say "exit status $rc (total $((SECONDS - t_start)) s)"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'echo; say "interrupted"; exit 130' INT
trap 'say "terminated"; exit 143' TERM HUP
make_root
[ "$use_tmpfs" -eq 1 ] && say "the chroot is on a tmpfs: $root (HS_FRESH_TMPFS=no puts it on the disk)"

say "checking commit $(git -C "$repo" log -1 --format='%h %s' "$head" | cut -c1-100)"
if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
  say "note: the work tree has uncommitted changes; they are not part of this check"
fi

# --- phase 1: the pristine chroot, from the cache or debootstrap ---------------------------------
if ! command -v debootstrap >/dev/null && [ ! -x /usr/sbin/debootstrap ]; then
  say "installing debootstrap on the host"
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends debootstrap >/dev/null ||
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends debootstrap >/dev/null; } ||
    die "cannot install debootstrap on the host"
fi
export PATH=$PATH:/usr/sbin:/sbin

untarred=0
if [ "$rebuild" -eq 0 ] && [ -s "$tarball" ]; then
  t=$SECONDS
  if tar --numeric-owner -xpf "$tarball" -C "$root"; then
    untarred=1
    say "phase untar (cached $tarball): $((SECONDS - t)) s"
  else
    say "the cached tarball does not extract; removing it and debootstrapping again"
    rm -f "$tarball"
    remove_root "$root" && make_root
  fi
fi
if [ "$untarred" -eq 0 ]; then
  t=$SECONDS
  say "debootstrap --variant=minbase $SUITE from $MIRROR (first run; cached afterwards)"
  debootstrap --variant=minbase "$SUITE" "$root" "$MIRROR" > "$root.debootstrap.log" 2>&1 || {
    tail -n 30 "$root.debootstrap.log" >&2; rm -f "$root.debootstrap.log"; die "debootstrap failed"; }
  rm -f "$root.debootstrap.log"
  # debootstrap may leave its own mounts (in containers): none may go into the tarball.
  unmount_all "$root" inside || die "cannot unmount what debootstrap mounted in $root"
  say "phase debootstrap: $((SECONDS - t)) s"
  t=$SECONDS
  # Written under a temporary name and renamed: a killed run never leaves a half-written cache.
  # /dev is left out (the host's /dev is bound there) and so is apt's downloaded package cache.
  tar --numeric-owner -cpf "$tarball.tmp.$$" -C "$root" --exclude='./dev/*' \
      --exclude='./var/cache/apt/archives/*.deb' . && mv -f "$tarball.tmp.$$" "$tarball" ||
    { rm -f "$tarball.tmp.$$"; die "cannot write the cache $tarball"; }
  say "phase cache write ($tarball, $(du -m "$tarball" | cut -f1) MB): $((SECONDS - t)) s"
fi

# --- phase 2: configure the chroot like a newly installed Debian 12 ------------------------------
# The sources of a default installation (the host uses the same archive): the release, its updates
# and the security archive, so package versions match the host's.
rm -f "$root/etc/apt/sources.list"
cat > "$root/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $MIRROR
Suites: $SUITE $SUITE-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $SECURITY_MIRROR
Suites: $SUITE-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
# No daemon starts inside a chroot (a package's postinst may try).
printf '#!/bin/sh\nexit 101\n' > "$root/usr/sbin/policy-rc.d"
chmod 755 "$root/usr/sbin/policy-rc.d"

mkdir -p "$root/proc" "$root/sys" "$root/dev" "$root/var/cache/apt/archives"
mount -t proc proc "$root/proc"
mount -t sysfs -o ro,nosuid,nodev,noexec sysfs "$root/sys" 2>/dev/null ||
  { mount --bind /sys "$root/sys" && mount -o remount,bind,ro "$root/sys"; }
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs "$root/dev/shm"
mount --bind "$CACHE/apt-archives" "$root/var/cache/apt/archives"
# The compiler cache: the host's ccache folder is bound on the chroot root's default one
# (~/.cache/ccache), so the build there reuses what the host's builds compiled and leaves what it
# compiles for the next check. Only the cache is shared; the chroot itself stays pristine (ccache
# is one of the packages install-deps.sh installs there). Hits need the same compiler, which a
# chroot of the same Debian 12 release has; CMakeLists.txt makes the paths relative.
mkdir -p "$ccache_dir" "$root/root/.cache/ccache"
mount --bind "$ccache_dir" "$root/root/.cache/ccache"
# apt downloads as the chroot's _apt user (its uid, not necessarily the host's).
chroot "$root" chown _apt:root /var/cache/apt/archives/partial

# --- phase 3: the checkout, cloned from the host at HEAD -----------------------------------------
t=$SECONDS
git clone --quiet --no-checkout "$repo" "$root$CLONE_IN_CHROOT"
git -C "$root$CLONE_IN_CHROOT" checkout --quiet --detach "$head"
[ "$(git -C "$root$CLONE_IN_CHROOT" rev-parse HEAD)" = "$head" ] || die "the clone is not at $head"
say "phase clone of $repo at ${head:0:12}: $((SECONDS - t)) s"

# The README's test command, as README.md (of that commit) writes it.
readme_cmd=$(awk '
  found == 0 && /^Build and run every test:[[:space:]]*$/ { found = 1; next }
  found == 1 && /^```/ { found = 2; next }
  found == 2 && /^```/ { exit }
  found == 2 { print }' "$root$CLONE_IN_CHROOT/README.md")
[ -n "$readme_cmd" ] || die "README.md has no fenced block after the line 'Build and run every test:'"

# A login-like root environment, nothing inherited from the caller (no QT_*, no HYDROSERVO_*).
chroot_cmd=(chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
            TERM="${TERM:-dumb}")
in_chroot() { "${chroot_cmd[@]}" "$@" 9>&-; }

# --- phase 4: the README command -----------------------------------------------------------------
say "phase README command, as root in $CLONE_IN_CHROOT:"
printf '    %s\n' "$readme_cmd"
printf 'set -e\ncd %s\n%s\n' "$CLONE_IN_CHROOT" "$readme_cmd" > "$root/root/readme-test-command.sh"
ccache_before=$(ccache_counts)
t=$SECONDS
# In the background and waited for, so that a signal to this script (CI's timeout, Ctrl+C) runs the
# clean-up at once instead of after the build; the clean-up kills what runs in the chroot.
in_chroot /bin/bash /root/readme-test-command.sh &
if ! wait $!; then
  die "the README's test command failed in a fresh Debian 12 (minbase) after $((SECONDS - t)) s; if a
package is missing, add it to tools/install-deps.sh (rerun with --keep to inspect the chroot)"
fi
say "phase README command: $((SECONDS - t)) s$(ccache_delta)"
# Nothing was skipped that tests/allowed-skips.txt does not allow (the tool of the tested commit).
"$root$CLONE_IN_CHROOT/tools/check-skips.sh" "$root$CLONE_IN_CHROOT/build" default ||
  die "the README's test command skipped tests that tests/allowed-skips.txt does not allow (above)"

# --- phase 5: the GUI opens a window on an X display ---------------------------------------------
if [ "$gui_check" -eq 1 ]; then
  t=$SECONDS
  say "phase GUI window: Xvfb installed for this check only (not by install-deps.sh)"
  in_chroot dpkg-query -W -f='${Package}\n' | sort > "$root/tmp/packages-before-xvfb"
  in_chroot /bin/sh -c 'DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends xvfb >/dev/null' ||
    die "cannot install xvfb in the chroot"
  in_chroot dpkg-query -W -f='${Package}\n' | sort | comm -13 "$root/tmp/packages-before-xvfb" - > "$root/tmp/packages-xvfb"
  "${chroot_cmd[@]}" /usr/bin/Xvfb :42 -screen 0 1920x1200x24 -nolisten tcp > "$root/tmp/xvfb.log" 2>&1 9>&- &
  xvfb_pid=$!
  for _ in $(seq 50); do [ -e "$root/tmp/.X11-unix/X42" ] && break; sleep 0.2; done
  [ -e "$root/tmp/.X11-unix/X42" ] || { cat "$root/tmp/xvfb.log" >&2; die "Xvfb did not start"; }
  # From another directory, presets found beside the executable, the xcb platform on :42.
  # Started without a shell function in between, so that $! is the GUI's process (sh and env exec).
  "${chroot_cmd[@]}" /bin/sh -c "cd /tmp && DISPLAY=:42 QT_QPA_PLATFORM=xcb exec $CLONE_IN_CHROOT/build/bin/hydroservo \
      --preset fig06 --screenshot /tmp/gui-window.png --quit-after 3 > /tmp/gui.log 2>&1" 9>&- &
  gui_pid=$!
  # What the running GUI has mapped (libraries, plugins loaded at run time, GL driver, fonts).
  sleep 2
  sed -n 's|^.* \(/.*\)$|\1|p' "/proc/$gui_pid/maps" 2>/dev/null | sort -u > "$root/tmp/gui-maps" || true
  wait "$gui_pid" || { cat "$root/tmp/gui.log" >&2; die "the GUI did not run on an X display (see the messages above)"; }
  # Qt warns but goes on without a font or with a broken platform integration: treat as failure.
  if grep -E 'QFontDatabase|Cannot find font|qt\.qpa|xkbcommon|Could not|Failed' "$root/tmp/gui.log" >&2; then
    die "the GUI printed the warnings above on an X display"
  fi
  [ -s "$root/tmp/gui.log" ] && sed 's/^/    hydroservo: /' "$root/tmp/gui.log"
  size=$(stat -c %s "$root/tmp/gui-window.png" 2>/dev/null || echo 0)
  [ "$size" -gt 20000 ] || { cat "$root/tmp/gui.log" >&2; die "no window screenshot (size $size)"; }
  # Nothing the GUI loaded may come from what xvfb brought in: install-deps.sh must provide it all.
  [ -s "$root/tmp/gui-maps" ] || die "could not read the GUI's memory map"
  sed "s|^$root||; s|^/usr/lib/|/lib/|" "$root/tmp/gui-maps" | { grep -v "^$CLONE_IN_CHROOT/" || true; } > "$root/tmp/gui-files"
  owners=$( { sed 's|^/lib/|/usr/lib/|' "$root/tmp/gui-files"; cat "$root/tmp/gui-files"; } |
    { in_chroot xargs dpkg-query -S 2>/dev/null || true; } | sed 's/: .*//; s/, /\n/g' | sed 's/:.*//' | sort -u)
  borrowed=$(printf '%s\n' "$owners" | comm -12 - "$root/tmp/packages-xvfb")
  [ -z "$borrowed" ] || die "the GUI uses packages that only xvfb brought in; add them to tools/install-deps.sh:
$borrowed"
  say "phase GUI window (xcb on Xvfb, screenshot $size bytes, $(wc -l < "$root/tmp/gui-files") files mapped from $(printf '%s\n' "$owners" | wc -l) packages, none from xvfb's): $((SECONDS - t)) s"
fi

#!/usr/bin/env bash
# The README's two commands on a Debian 12 machine that never had the packages: a minimal root made
# by debootstrap (variant minbase), this checkout copied in, then `./bootstrap.sh`,
# `./bootstrap.sh test` and `./bootstrap.sh web` run inside it with chroot. A package missing from bootstrap.sh fails here,
# where a machine that already has it would pass (glslang-dev's CMake package names
# glslangValidator, which only glslang-tools ships). SPECAA_FRESH_ROOT_SANITIZE=1 also runs
# `./bootstrap.sh sanitize` inside (the sanitizer stage on the fresh root's libraries and drivers).
#
# Needs root, debootstrap, and the Debian archive that apt uses on this machine (read from its
# sources, so the fresh root gets the same suite, updates and security packages). About 2 minutes
# for the root, plus the two commands. The root lives in a temporary folder removed at the end
# (SPECAA_KEEP_FRESH_ROOT=1 keeps it for a look).
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
suite=bookworm

fail() { echo "fresh-root check: $*" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || fail "needs root (debootstrap and chroot)"
command -v debootstrap >/dev/null || fail "debootstrap is not installed (apt-get install debootstrap)"

# The archive for $suite as this machine's apt has it (deb822 .sources or one-line sources.list).
sources_file=""
mirror=""
for file in /etc/apt/sources.list.d/*.sources; do
  [ -e "$file" ] || continue
  uri="$(awk -v suite="$suite" '/^URIs:/ {uri = $2} /^Suites:/ {for (i = 2; i <= NF; ++i) if ($i == suite) {print uri; exit}}' "$file")"
  if [ -n "$uri" ]; then mirror="$uri"; sources_file="$file"; break; fi
done
if [ -z "$mirror" ] && [ -e /etc/apt/sources.list ]; then
  mirror="$(awk -v suite="$suite" '$1 == "deb" && $3 == suite {print $2; exit}' /etc/apt/sources.list)"
fi
[ -n "$mirror" ] || fail "no apt source for Debian $suite on this machine"

root="$(mktemp -d /var/tmp/specaa-fresh-root.XXXXXX)"
# mktemp makes the folder 0700; it becomes the root's /, which is 0755 on every machine (the browser
# check runs its browsers as nobody, who must reach /usr/bin).
chmod 755 "$root"
cleanup() {
  for mount_point in dev/pts dev proc sys; do
    mountpoint -q "$root/$mount_point" && umount -l "$root/$mount_point"
  done
  if [ "${SPECAA_KEEP_FRESH_ROOT:-0}" = 1 ]; then echo "fresh-root check: kept $root" >&2; else rm -rf "$root"; fi
}
trap cleanup EXIT

start=$SECONDS
echo "fresh-root check: debootstrap --variant=minbase $suite into $root"
debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$root.debootstrap.log" 2>&1 ||
  { tail -n 20 "$root.debootstrap.log" >&2; rm -f "$root.debootstrap.log"; fail "debootstrap failed"; }
rm -f "$root.debootstrap.log"

# The same apt sources and settings as this machine, so that the root sees what a new machine would.
if [ -n "$sources_file" ]; then
  : >"$root/etc/apt/sources.list"
  cp "$sources_file" "$root/etc/apt/sources.list.d/"
fi
cp -r /etc/apt/apt.conf.d/. "$root/etc/apt/apt.conf.d/"
# This machine's own trust and pip settings (a local CA in front of the registries, say): the
# network as this machine sees it, not a package. ca-certificates, installed by bootstrap.sh,
# folds the local certificates into the root's bundle.
if [ -d /usr/local/share/ca-certificates ]; then
  mkdir -p "$root/usr/local/share/ca-certificates"
  cp -r /usr/local/share/ca-certificates/. "$root/usr/local/share/ca-certificates/"
fi
[ -e /etc/pip.conf ] && cp /etc/pip.conf "$root/etc/pip.conf"

# The checkout as git sees it (tracked and untracked files, not ignored ones: no build outputs).
mkdir "$root/specaa"
(cd "$repo" && git ls-files -z --cached --others --exclude-standard | xargs -0 -I{} sh -c 'test -e "{}" && printf "%s\0" "{}"' |
  tar --null -T - -cf -) | tar -xf - -C "$root/specaa"

mount -t proc proc "$root/proc"
mount -t sysfs sys "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"

run_inside() {
  echo "fresh-root check: $*"
  local began=$SECONDS
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
    /bin/bash -c "cd /specaa && $*"
  echo "fresh-root check: $* took $((SECONDS - began)) s"
}
run_inside ./bootstrap.sh
run_inside ./bootstrap.sh test
run_inside ./bootstrap.sh web # the browsers, their sandboxes and three.js on a machine that never had them
[ "${SPECAA_FRESH_ROOT_SANITIZE:-0}" = 1 ] && run_inside ./bootstrap.sh sanitize
echo "fresh-root check: passed in $((SECONDS - start)) s"

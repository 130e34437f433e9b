#!/usr/bin/env bash
# Packaging: `cmake --install` (DESTDIR staging, prefix /usr as in the Debian package) puts the
# binaries, the default configuration, the systemd unit, the udev rule and the sysusers entry
# where systemd, udev and the unit's ExecStart expect them; then `cpack -G DEB` with the
# project's CPack configuration packages that staged tree, and `dpkg-deb -c` lists the same files
# (plus the maintainer scripts and conffiles in the control part). The package step skips with a
# message when dpkg-deb or cpack is missing.
#   install_test.sh BUILD_DIR SOURCE_DIR
# The package is made from the staged tree (CPACK_INSTALLED_DIRECTORIES) rather than by cpack's
# own install run, which first builds the whole project ("preinstall"): a test must never
# rebuild binaries that other tests are running.
set -euo pipefail
BUILD_DIR="$1"
SOURCE_DIR="$2"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/affordance-install-test.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# Paths inside the installed system (relative to /). Keep in sync with deploy/CMakeLists.txt.
EXPECTED=(
  usr/bin/affordanced
  usr/bin/affordance
  usr/bin/affordance-admin
  etc/affordanced/affordanced.yaml
  lib/systemd/system/affordanced.service
  lib/udev/rules.d/60-affordance-kinect.rules
  usr/lib/sysusers.d/affordance.conf
  usr/share/doc/affordance/README.md
)

# 1. cmake --install into a DESTDIR.
ROOT="$WORK/root"
if ! DESTDIR="$ROOT" cmake --install "$BUILD_DIR" --prefix /usr >"$WORK/install.log" 2>&1; then
  cat "$WORK/install.log" >&2
  fail "cmake --install $BUILD_DIR failed"
  exit 1
fi
for path in "${EXPECTED[@]}"; do
  [[ -f "$ROOT/$path" ]] || fail "cmake --install did not install /$path"
done
for binary in usr/bin/affordanced usr/bin/affordance; do
  [[ -x "$ROOT/$binary" ]] || fail "/$binary is not executable"
done
# The packaged configuration is the repository's with the installed paths (deploy/CMakeLists.txt):
# every other line is unchanged, and the seed manifest it names is installed.
diff <(grep -vE '^(store|seed_manifest):' "$ROOT/etc/affordanced/affordanced.yaml") \
  <(grep -vE '^(store|seed_manifest):' "$SOURCE_DIR/config/affordanced.yaml") >/dev/null ||
  fail "/etc/affordanced/affordanced.yaml differs from config/affordanced.yaml beyond its paths"
yaml_seed=$(sed -n 's/^seed_manifest: *\([^ ]*\).*/\1/p' "$ROOT/etc/affordanced/affordanced.yaml")
[[ "$yaml_seed" == /* && -f "$ROOT$yaml_seed" ]] ||
  fail "the installed configuration's seed_manifest '$yaml_seed' is not an installed file"
cmp -s "$ROOT/lib/systemd/system/affordanced.service" "$SOURCE_DIR/deploy/affordanced.service" ||
  fail "the installed unit differs from deploy/affordanced.service"
cmp -s "$ROOT/lib/udev/rules.d/60-affordance-kinect.rules" \
  "$SOURCE_DIR/deploy/60-affordance-kinect.rules" || fail "the installed udev rule differs"
# The unit starts the binary and reads the configuration at the paths installed above.
exec_start=$(sed -n 's/^ExecStart=//p' "$ROOT/lib/systemd/system/affordanced.service")
unit_binary=${exec_start%% *}
[[ -x "$ROOT$unit_binary" ]] || fail "ExecStart binary $unit_binary is not installed"
unit_config=$(sed -n 's/.*--config \([^ ]*\).*/\1/p' <<<"$exec_start")
[[ -f "$ROOT$unit_config" ]] || fail "ExecStart --config $unit_config is not installed"
unit_seed=$(sed -n 's/.*--seed-manifest \([^ ]*\).*/\1/p' <<<"$exec_start")
[[ -z "$unit_seed" || -f "$ROOT$unit_seed" ]] ||
  fail "ExecStart --seed-manifest $unit_seed is not installed"
[[ -z "$unit_seed" ]] || while IFS=, read -r file _; do  # the manifest's clouds came along
  [[ "$file" == file || -f "$(dirname "$ROOT$unit_seed")/$file" ]] ||
    fail "seed cloud $file of $unit_seed is not installed"
done <"$ROOT$unit_seed"
# The installed daemon accepts the installed configuration. --check-config runs the start-up
# checks, which read the seed manifest and need the store's folder: the staged tree stands in
# for / (the seed under $ROOT), and the store's StateDirectory (/var/lib/affordanced), which
# systemd creates at the first start, by a folder that exists here.
mkdir -p "$WORK/state"
"$ROOT/usr/bin/affordanced" --config "$ROOT/etc/affordanced/affordanced.yaml" --check-config \
  --store "$WORK/state/affordance.db" --seed-manifest "$ROOT$unit_seed" \
  >"$WORK/check-config.log" 2>&1 || {
  cat "$WORK/check-config.log" >&2
  fail "affordanced --check-config rejects the installed configuration"
}
echo "cmake --install: ${#EXPECTED[@]} files in place under $ROOT"

# 2. cpack -G DEB, dpkg-deb -c.
if ! command -v dpkg-deb >/dev/null || ! command -v cpack >/dev/null; then
  echo "SKIP: dpkg-deb or cpack not installed; the Debian package was not built"
  [[ $failures -eq 0 ]] && exit 0
  exit 1
fi
if ! cpack -G DEB --config "$BUILD_DIR/CPackConfig.cmake" -B "$WORK/package" \
  -D CPACK_INSTALL_CMAKE_PROJECTS= -D "CPACK_INSTALLED_DIRECTORIES=$ROOT;." \
  >"$WORK/cpack.log" 2>&1; then
  cat "$WORK/cpack.log" >&2
  fail "cpack -G DEB failed"
  exit 1
fi
shopt -s nullglob
debs=("$WORK"/package/*.deb)
if [[ ${#debs[@]} -ne 1 ]]; then
  cat "$WORK/cpack.log" >&2
  fail "cpack made ${#debs[@]} .deb files, expected 1"
  exit 1
fi
deb="${debs[0]}"
dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's|^\./||' >"$WORK/contents"
for path in "${EXPECTED[@]}"; do
  grep -qxF "$path" "$WORK/contents" || fail "$(basename "$deb") does not contain /$path"
done
[[ "$(dpkg-deb -f "$deb" Package)" == affordance ]] || fail "package name is not affordance"
mkdir -p "$WORK/control"
dpkg-deb -e "$deb" "$WORK/control"
for script in postinst prerm conffiles; do
  [[ -f "$WORK/control/$script" ]] || fail "control part lacks $script"
done
grep -qxF /etc/affordanced/affordanced.yaml "$WORK/control/conffiles" ||
  fail "/etc/affordanced/affordanced.yaml is not a conffile"
echo "cpack -G DEB: $(basename "$deb") lists all ${#EXPECTED[@]} files"
[[ $failures -eq 0 ]] || {
  echo "$failures check(s) failed" >&2
  exit 1
}
echo "install test passed"

#!/bin/sh
# Install test (CTest "install"): `cmake --install BUILD --prefix TMP`, then the installed
# hydroservo-cli, hydroservo-figures (also through `hydroservo-cli figures`) and, when built,
# hydroservo (offscreen) run from another working directory and find their presets beside
# themselves (<prefix>/share/hydroservo/presets, .../lessons), HYDROSERVO_PRESET_DIR unset.
# Writes only into a temporary directory, removed at the end (the build tree's install_manifest.txt,
# which cmake --install rewrites, is put back as it was).
# With the Python module built, the installed package imports from <prefix>/SITE_DIR (the path
# `cmake --install` used) and runs the default preset it finds beside itself.
#   usage: install_test.sh CMAKE BUILD_DIR WITH_GUI(0|1) [PYTHON SITE_DIR]
set -eu
cmake=$1 build=$2 with_gui=$3 python=${4:-} site_dir=${5:-}
presets_src=$(cd "$(dirname "$0")/../resources/presets" && pwd)
lessons_src=$(cd "$(dirname "$0")/../resources/lessons" && pwd)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hydroservo-install-test.XXXXXX")
manifest=$build/install_manifest.txt
[ -f "$manifest" ] && cp -p "$manifest" "$tmp/manifest.saved"
cleanup() {
  if [ -f "$tmp/manifest.saved" ]; then cp -p "$tmp/manifest.saved" "$manifest"; else rm -f "$manifest"; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

fail() { echo "install test FAILED: $*" >&2; exit 1; }
step() { echo "--- $*"; }

prefix=$tmp/prefix
step "cmake --install $build --prefix $prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "cmake --install"; }

expect_file() { [ -s "$prefix/$1" ] || fail "not installed: $1"; }
expect_file bin/hydroservo-cli
expect_file bin/hydroservo-figures
# Every preset of the source tree (resources/presets, beside this script's directory).
for f in "$presets_src"/*.json; do expect_file "share/hydroservo/presets/${f##*/}"; done
for f in "$lessons_src"/*.json; do expect_file "share/hydroservo/lessons/${f##*/}"; done
if [ "$with_gui" = 1 ]; then
  expect_file bin/hydroservo
  expect_file share/applications/hydroservo.desktop
  expect_file share/icons/hicolor/scalable/apps/hydroservo.svg
fi

# Another working directory, nothing pointing back at the build or source tree, settings and
# caches of the GUI in the temporary directory.
mkdir "$tmp/work" "$tmp/home"
cd "$tmp/work"
unset HYDROSERVO_PRESET_DIR
export HOME="$tmp/home" XDG_CONFIG_HOME="$tmp/home/.config" XDG_CACHE_HOME="$tmp/home/.cache" \
  XDG_DATA_HOME="$tmp/home/.local/share" XDG_RUNTIME_DIR="$tmp/home/run" QT_QPA_PLATFORM=offscreen
mkdir -m 700 "$XDG_RUNTIME_DIR"
bin=$prefix/bin

step "hydroservo-cli --list-presets"
"$bin/hydroservo-cli" --list-presets > presets.txt || fail "hydroservo-cli --list-presets"
real_prefix=$(cd "$prefix" && pwd -P)
grep -qx "Presets in $real_prefix/share/hydroservo/presets:" presets.txt ||
  { cat presets.txt; fail "the presets are not looked up in $real_prefix/share/hydroservo/presets"; }
for p in default fig06 fig07; do grep -q "^  $p " presets.txt || { cat presets.txt; fail "preset $p not listed"; }; done

step "hydroservo-cli lesson --verify --all (the installed lessons, found beside the program)"
"$bin/hydroservo-cli" lesson --verify --all > lessons.txt || { cat lessons.txt; fail "hydroservo-cli lesson --verify --all"; }
grep -q "$real_prefix/share/hydroservo/lessons/01-stick-slip.json" lessons.txt ||
  { cat lessons.txt; fail "the lessons are not looked up in $real_prefix/share/hydroservo/lessons"; }

step "hydroservo-cli --preset fig06"
"$bin/hydroservo-cli" --preset fig06 --duration 20 --csv run.csv --summary summary.json ||
  fail "hydroservo-cli --preset fig06"
[ "$(head -n 1 run.csv | cut -d, -f1-4)" = "t,z,y,v" ] || fail "run.csv has no CSV header"
grep -q stuck summary.json || fail "summary.json has no stuck fraction"

step "hydroservo-cli sweep --preset fig07"
"$bin/hydroservo-cli" sweep --preset fig07 --duration 10 --out sweep > /dev/null || fail "hydroservo-cli sweep --preset fig07"
[ -s sweep/summary.csv ] || fail "sweep wrote no summary.csv"

step "hydroservo-figures --preset fig06"
"$bin/hydroservo-figures" --out figures --preset fig06 --size 400x300 || fail "hydroservo-figures"
[ -s figures/fig06.png ] || fail "hydroservo-figures wrote no figures/fig06.png"

step "hydroservo-cli figures --preset fig07"
"$bin/hydroservo-cli" figures --out figures-cli --preset fig07 --size 400x300 || fail "hydroservo-cli figures"
[ -s figures-cli/fig07.png ] || fail "hydroservo-cli figures wrote no figures-cli/fig07.png"

if [ "$with_gui" = 1 ]; then
  step "hydroservo --preset fig06 --screenshot (offscreen)"
  "$bin/hydroservo" --preset fig06 --screenshot gui.png --quit-after 1 || fail "hydroservo --preset fig06"
  [ -s gui.png ] || fail "hydroservo wrote no screenshot"
  step "hydroservo --view servo --view-image (offscreen)"
  "$bin/hydroservo" --view servo --view-image servo.svg --quit-after 1 || fail "hydroservo --view servo"
  grep -q "<svg" servo.svg || fail "hydroservo wrote no SVG of the animated servo"
  step "hydroservo --view nonsense is refused"
  if "$bin/hydroservo" --view nonsense --quit-after 1 2> view.err; then fail "--view nonsense was accepted"; fi
  grep -q "servo|cursor|marks|lesson|friction|study|parameters" view.err || fail "--view nonsense: no list of views"
fi

if [ -n "$python" ]; then
  step "$python: import hydroservo from $prefix/$site_dir, run its default preset"
  expect_file "$site_dir/hydroservo/__init__.py"
  expect_file "$site_dir/hydroservo/dask.py"
  PYTHONPATH="$prefix/$site_dir" PYTHONDONTWRITEBYTECODE=1 "$python" -c "
import hydroservo, os, sys
assert os.path.realpath(hydroservo.__file__).startswith(os.path.realpath(sys.argv[1]) + '/'), hydroservo.__file__
r = hydroservo.run('default')
assert r.ok and len(r.samples) == 2001, r
print('hydroservo', hydroservo.__version__, 'from', hydroservo.__file__, ':', r)
" "$real_prefix" || fail "the installed Python module"
fi

# Nothing was written beside the installed programs.
[ -z "$(find "$prefix" -newer "$tmp/install.log" -type f)" ] ||
  { find "$prefix" -newer "$tmp/install.log" -type f; fail "files written into the prefix"; }
echo "install test passed"

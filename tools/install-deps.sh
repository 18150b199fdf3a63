#!/usr/bin/env bash
# Installs, as root on Debian 12, the packages HydroServo builds, tests and runs with, if missing.
# Silent when everything is installed (checked with dpkg-query). Nothing is assumed beyond a
# minimal Debian 12 (debootstrap --variant=minbase): apt installs without recommends, so every
# package needed is named here. tools/check-fresh-machine.sh proves the list in such a chroot.
# To add a package: append it to the group it belongs to, with the reason if it is not obvious.
set -euo pipefail
packages=(
  # Build tools (cmake brings ctest). ccache: CMake compiles through it when it is there
  # (CMakeLists.txt), so a rebuild of unchanged sources takes seconds (docs/testing.md).
  cmake ninja-build g++ pkg-config ccache
  # Qt 6.4. Qt6Charts' CMake package needs Qt6OpenGL (libqt6opengl6-dev), and Qt6Gui's needs OpenGL.
  qt6-base-dev qt6-charts-dev qt6-svg-dev libqt6opengl6-dev libgl1-mesa-dev
  # Libraries of the model, the scenario files and the benchmarks.
  libeigen3-dev libboost-dev libboost-math-dev nlohmann-json3-dev libbenchmark-dev
  # The fit's optimiser (model/fit.cpp): nlopt.hpp and libnlopt_cxx.
  libnlopt-cxx-dev
  # At run time, GUI and figures. Debian 12 has the xcb and offscreen platform plugins in
  # libqt6gui6 (which depends on the xcb and xkbcommon libraries); qt6-qpa-plugins holds the others
  # and is named so the platform plugins are there whichever package carries them. A font:
  # without one Qt draws no text (fontconfig only depends on "some font").
  qt6-qpa-plugins fonts-dejavu-core
  # The MP4 and GIF animations (hydroservo-cli animate, the GUI's animation export) are encoded
  # by ffmpeg; without it those exports fail with a message, and their tests would skip.
  ffmpeg
  # The Python module (python/): pybind11 and Python's headers to build it, numpy and pandas at run
  # time, pytest for its suite (tst_python), dask.distributed for hydroservo.dask and its tests.
  python3 python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pandas python3-pytest python3-distributed
  # Tests: tst_csv compiles a German locale with localedef, which needs the locale sources.
  locales
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

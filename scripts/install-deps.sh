#!/usr/bin/env bash
# Installs, from Debian 12 packages, whatever dfnkit needs to build and test and is missing.
# Safe to run again: it only calls apt-get when a package is absent.
set -euo pipefail

packages=(
  # toolchain
  cmake make g++ clang libclang-rt-14-dev
  # libraries: CGAL (LGPL kernel parts) with GMP/MPFR; JSON, command line, Exodus II
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev nlohmann-json3-dev libcli11-dev
  libexodusii-dev libnetcdf-dev libtet1.5-dev libboost-graph-dev
  # the mesher's parallel stages (oneTBB, Apache-2.0)
  libtbb-dev
  # compressed .vtu (vtkZLibDataCompressor)
  zlib1g-dev
  # tests and benchmarks
  catch2 librapidcheck-dev libbenchmark-dev
  # independent readers our files are checked against
  gmsh python3-gmsh python3-meshio python3-numpy python3-netcdf4 netcdf-bin
  # the HTML report is rendered in a headless browser (tests/python/report_render.py)
  chromium
  # VTK's own readers (the ones ParaView uses) for our .vtu and .vtk
  python3-vtk9
  # the Python package (python/): pybind11, pip/setuptools for `pip install --no-build-isolation .`, pytest
  python3-dev pybind11-dev python3-pybind11 python3-setuptools python3-wheel python3-pip python3-pytest
  # the layout check (scripts/check_structure.py) reads function extents with ctags
  universal-ctags
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

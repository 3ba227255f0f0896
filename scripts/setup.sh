#!/usr/bin/env bash
# Installs everything the build, the tests and the demo need, from Debian's
# packages only. Idempotent: a second run installs nothing and is quick.
set -euo pipefail

PACKAGES=(
  build-essential cmake            # Debian's CMake 3.25 (/usr/bin/cmake) is the one we use
  libopenmesh-dev libeigen3-dev libsuitesparse-dev
  libmetis-dev                     # a balanced vertex separator (split_cholesky.cpp); CHOLMOD has the library
  pybind11-dev python3-dev python3-numpy python3-pytest
  libgtest-dev nlohmann-json3-dev
  clang libclang-rt-14-dev          # tests/fuzz: libFuzzer with ASan + UBSan (tests/fuzz/run.sh)
  libopenblas0-pthread             # threaded BLAS under CHOLMOD's supernodal factorisation
  blender
  libcgal-demo                     # real meshes (data/meshes/*.off) for the real-mesh tests
)

missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$p" == \#* ]] && continue
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: all Debian packages present"
fi

# Debian's default BLAS is the single-threaded reference one; select OpenBLAS.
arch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)
for lib in libblas.so.3 liblapack.so.3; do
  alt="/usr/lib/$arch/openblas-pthread/$lib"
  if [ -e "$alt" ]; then
    $SUDO update-alternatives --quiet --set "$lib-$arch" "$alt" 2>/dev/null || true
  fi
done

# The newest bpy (Blender as a Python module) and pytest for the python3 first on PATH: tests/blender/run_bpy.py.
python3 -c "import importlib.util as u, sys; sys.exit(not (u.find_spec('bpy') and u.find_spec('pytest')))" || python3 -m pip install --quiet bpy pytest

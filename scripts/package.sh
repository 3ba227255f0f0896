#!/usr/bin/env bash
# Builds dist/constrained_uv-VERSION-linux-x86_64.zip: the add-on (a legacy
# add-on and a Blender 4.2+ extension in one folder), the native module the
# build copied into addon/constrained_uv/, and the shared libraries it needs
# (constrained_uv/libs/, loaded from there by native.py in the order of
# libs/load_order.txt), so that it installs through Preferences on a machine
# without the -dev packages. The C and C++ runtimes (libc, libm, libstdc++,
# libgcc_s) are left to the system, as Blender itself needs them.
#
#   scripts/package.sh [DIST_DIR]      (default: dist/; prints the zip's path)
set -euo pipefail
cd "$(dirname "$0")/.."
DIST=$(realpath -m "${1:-dist}")
ADDON=addon/constrained_uv

shopt -s nullglob
modules=("$ADDON"/cuv_native*.so)
if [ ${#modules[@]} -ne 1 ]; then
  echo "package: expected one $ADDON/cuv_native*.so (run scripts/build.sh), found ${#modules[@]}" >&2
  exit 1
fi
module=${modules[0]}
version=$(sed -n 's/^version = "\(.*\)"$/\1/p' "$ADDON/blender_manifest.toml")
[ -n "$version" ] || { echo "package: no version in blender_manifest.toml" >&2; exit 1; }

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
out="$stage/constrained_uv"
mkdir -p "$out/libs"
cp "$ADDON"/*.py "$ADDON/blender_manifest.toml" "$module" "$out/"

# Every library the module needs, transitively, except the system runtimes.
ldd "$module" | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | while read -r soname path; do
  case "$soname" in
    libc.so.*|libm.so.*|libstdc++.so.*|libgcc_s.so.*|libpthread.so.*|libdl.so.*|librt.so.*|ld-linux*) ;;
    *) cp -L "$path" "$out/libs/$soname" ;;
  esac
done

# Load order: a library after the bundled ones it needs (readelf's NEEDED).
python3 - "$out/libs" <<'PY'
import os, subprocess, sys
folder = sys.argv[1]
names = sorted(os.listdir(folder))
needs = {}
for name in names:
    dynamic = subprocess.run(["readelf", "-d", os.path.join(folder, name)],
                             capture_output=True, text=True, check=True).stdout
    needs[name] = [line.split("[")[1].split("]")[0] for line in dynamic.splitlines()
                   if "(NEEDED)" in line and line.split("[")[1].split("]")[0] in names]
order, seen = [], set()
def visit(name, path=()):
    if name in seen:
        return
    if name in path:
        raise SystemExit(f"package: dependency cycle through {name}")
    for dep in needs[name]:
        visit(dep, path + (name,))
    seen.add(name)
    order.append(name)
for name in names:
    visit(name)
with open(os.path.join(folder, "load_order.txt"), "w") as handle:
    handle.write("\n".join(order) + "\n")
PY

mkdir -p "$DIST"
zip_path="$DIST/constrained_uv-$version-linux-x86_64.zip"
python3 - "$stage" "$zip_path" <<'PY'
import os, sys, zipfile
stage, target = sys.argv[1], sys.argv[2]
temporary = target + ".tmp"
with zipfile.ZipFile(temporary, "w", zipfile.ZIP_DEFLATED) as archive:
    for folder, dirs, files in os.walk(stage):
        dirs.sort()
        for name in sorted(files):
            path = os.path.join(folder, name)
            info = zipfile.ZipInfo(os.path.relpath(path, stage), date_time=(2024, 1, 1, 0, 0, 0))
            info.external_attr = (0o755 if name.endswith(".so") or ".so." in name else 0o644) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            with open(path, "rb") as handle:
                archive.writestr(info, handle.read())
os.replace(temporary, target)
PY
echo "$zip_path"

#!/usr/bin/env bash
# The Debian packages that `cpack -G DEB` made, installed into an empty root as
# a site would install them, without touching this machine's /usr:
#   - their control fields: names, dependencies;
#   - `dpkg --root <work>/root -i` (dependencies forced: the root holds no
#     ParaView), which runs the postinst with DPKG_ROOT=<work>/root;
#   - a copy of this machine's pvpython put at <root>/usr/bin reads
#     <root>/usr/bin/paraview.conf as the real one reads /usr/bin/paraview.conf,
#     and loads the plugin by name from <root>, with no PV_PLUGIN_PATH;
#   - the CMake package used from <root>/usr (it was made for /usr): relocatable;
#   - `dpkg -r` takes the line out of paraview.conf again and keeps others.
#   test_debian_package.sh <package-dir> <work-dir> <source-dir> <build-dir> <cmake> <libdir>
#                          <python: ON if the Python module is built>
set -euo pipefail
packages=$1 work=$2 source=$3 build=$4 cmake=$5 libdir=$6 python=$7
root="$work/root"
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
in_root() {
  dpkg --root="$root" --force-script-chrootless --force-not-root --log=/dev/null "$@"
}

mapfile -t debs < <(find "$packages" -maxdepth 1 -name '*.deb' | sort)
[ ${#debs[@]} -eq 2 ] || fail "expected 2 packages in $packages, found: ${debs[*]:-none}"
runtime=$(printf '%s\n' "${debs[@]}" | grep '/paraview-schlieren_') || fail "no runtime package"
dev=$(printf '%s\n' "${debs[@]}" | grep '/paraview-schlieren-dev_') || fail "no -dev package"
for deb in "$runtime" "$dev"; do
  echo "== $(basename "$deb")"
  dpkg-deb --field "$deb" Package Version Architecture Depends Recommends
done
depends=$(dpkg-deb --field "$runtime" Depends)
for needed in 'paraview (>= 5.11' 'paraview (<< 5.11' libtbb12 libfftw3-double3 libc6; do
  grep -qF "$needed" <<<"$depends" || fail "runtime Depends lacks '$needed': $depends"
done
if grep -q -- '-dev' <<<"$depends"; then fail "runtime Depends names a -dev package: $depends"; fi
dev_depends=$(dpkg-deb --field "$dev" Depends)
for needed in paraview-schlieren paraview-dev libtbb-dev libfftw3-dev pkg-config; do
  grep -qF "$needed" <<<"$dev_depends" || fail "-dev Depends lacks '$needed': $dev_depends"
done

# An empty root with an empty dpkg database; /usr/bin as ParaView's package would leave it.
rm -rf "$work"
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers" \
  "$root/usr/bin"
touch "$root/var/lib/dpkg/status" "$root/var/lib/dpkg/available"
in_root --force-depends -i "${debs[@]}"
in_root -l 'paraview-schlieren*' | grep -E '^ii' || fail "not installed in $root"
plugins="$root/usr/$libdir/paraview-5.11/plugins"
expected=("$plugins/Schlieren/Schlieren.so" "$plugins/Schlieren.plugins.xml"
  "$root/usr/$libdir/cmake/Schlieren/SchlierenConfig.cmake"
  "$root/usr/include/schlieren/vtk/vtkSchlierenImageFilter.h")
if [ "$python" = ON ]; then
  expected+=("$root/usr/lib/python3/dist-packages/schlieren/__init__.py")
fi
for f in "${expected[@]}"; do
  [ -f "$f" ] || fail "not in the packages: ${f#"$root"}"
done
if grep -rlF "$build" "$root/usr/$libdir/cmake/Schlieren"; then
  fail "the CMake package names the build folder $build"
fi
conf="$root/usr/bin/paraview.conf"
echo "paraview.conf: $(cat "$conf")"
[ "$(cat "$conf")" = "../$libdir/paraview-5.11/plugins/Schlieren.plugins.xml" ] ||
  fail "paraview.conf after install: $(cat "$conf")"

cp "$(readlink -f "$(command -v pvpython)")" "$root/usr/bin/pvpython"
(cd "$work" && env -u PV_PLUGIN_PATH -u PV_PLUGIN_CONFIG_FILE \
  "$root/usr/bin/pvpython" --force-offscreen-rendering "$source/Testing/Install/TestInstalledPython.py" \
  by-name "$plugins/Schlieren" "$source/Data/demo_volume.vti")
rm "$root/usr/bin/pvpython"

"$cmake" -S "$source/Testing/Install/Relocated" -B "$work/relocated" \
  -DCMAKE_PREFIX_PATH="$root/usr" >"$work/relocated.log" 2>&1 ||
  { cat "$work/relocated.log"; fail "the CMake package does not work from $root/usr"; }
grep 'Schlieren::' "$work/relocated.log"

# Reinstalling adds no second line; an administrator's own line survives removal.
in_root --force-depends -i "$runtime"
echo "../lib/site/other.plugins.xml" >>"$conf"
[ "$(grep -c 'Schlieren.plugins.xml' "$conf")" -eq 1 ] || fail "after reinstall: $(cat "$conf")"
in_root -r paraview-schlieren-dev paraview-schlieren
[ "$(cat "$conf")" = "../lib/site/other.plugins.xml" ] || fail "after remove: $(cat "$conf")"
[ ! -e "$plugins/Schlieren/Schlieren.so" ] || fail "the plugin is still there after remove"
# A paraview.conf that only the package wrote goes with it.
rm "$conf"
in_root --force-depends -i "$runtime"
in_root -P paraview-schlieren
[ ! -e "$conf" ] || fail "paraview.conf left behind with: $(cat "$conf")"
echo "installed into and removed from $root; pvpython found the plugin by name there"

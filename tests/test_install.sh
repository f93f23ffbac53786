#!/usr/bin/env bash
# test_install: `cmake --install` lays out the tree the Debian package ships (cpack installs the
# same rules into /usr), and the installed programs run from it: the workbench finds the
# installed sample, not the source tree's.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR VERSION
set -u
build=$1
source=$2
version=$3

prefix=$(mktemp -d "${TMPDIR:-/tmp}/xtas-install.XXXXXX")
trap 'rm -rf "$prefix"' EXIT
prefix=$(cd "$prefix" && pwd -P) # the workbench reports its paths resolved
fail() { echo "test_install: FAIL: $*" >&2; exit 1; }

if ! cmake --install "$build" --prefix "$prefix" >"$prefix/install.log" 2>&1; then
    cat "$prefix/install.log" >&2
    fail "cmake --install $build --prefix $prefix failed (are xtas and xtas-workbench built?)"
fi

missing=()
for f in bin/xtas bin/xtas-workbench \
         share/applications/xtas-workbench.desktop \
         share/icons/hicolor/scalable/apps/xtas.svg \
         share/icons/hicolor/64x64/apps/xtas.png \
         share/xtas/samples/toycar/dataset.json; do
    [ -e "$prefix/$f" ] || missing+=("$f")
done
for f in bin/xtas bin/xtas-workbench; do
    [ ! -e "$prefix/$f" ] || [ -x "$prefix/$f" ] || missing+=("$f (not executable)")
done
# One .qm per translations/*.ts.
for ts in "$source"/translations/*.ts; do
    qm=$(basename "${ts%.ts}").qm
    [ -s "$prefix/share/xtas/translations/$qm" ] || missing+=("share/xtas/translations/$qm")
done
# Every file of the sample, not just its index.
while read -r f; do
    [ -e "$prefix/share/xtas/samples/toycar/$f" ] || missing+=("share/xtas/samples/toycar/${f#./}")
done < <(cd "$source/samples/toycar" && find . -type f)
[ ${#missing[@]} -eq 0 ] || fail "not installed under $prefix: ${missing[*]}"

# The desktop entry starts an installed program and names an installed icon.
desktop=$prefix/share/applications/xtas-workbench.desktop
exec_prog=$(sed -n 's/^Exec=\([^ ]*\).*/\1/p' "$desktop")
icon=$(sed -n 's/^Icon=//p' "$desktop")
[ -x "$prefix/bin/$exec_prog" ] || fail "desktop entry Exec=$exec_prog is not an installed program"
[ -e "$prefix/share/icons/hicolor/scalable/apps/$icon.svg" ] || fail "desktop entry Icon=$icon is not an installed icon"
if command -v desktop-file-validate >/dev/null; then
    desktop-file-validate "$desktop" || fail "desktop-file-validate rejects $desktop"
else
    echo "test_install: desktop-file-validate not found (desktop-file-utils); entry not validated"
fi

out=$("$prefix/bin/xtas" --version 2>&1) || fail "installed xtas --version failed: $out"
[[ $out == *"$version"* ]] || fail "installed xtas --version says \"$out\", expected $version"

# The installed workbench, headless and with its own settings, opens its default dataset and
# then stops at a stream that does not exist; the message names the folder it opened.
export QT_QPA_PLATFORM=offscreen XDG_CONFIG_HOME=$prefix/config XDG_DATA_HOME=$prefix/data XDG_CACHE_HOME=$prefix/cache
out=$("$prefix/bin/xtas-workbench" --help 2>&1) || fail "installed xtas-workbench --help failed: $out"
out=$(timeout 120 "$prefix/bin/xtas-workbench" --stream xtas-install-probe --screenshot "$prefix/probe.png" 2>&1)
rc=$?
expected="no stream named \"xtas-install-probe\" in $prefix/share/xtas/samples/toycar"
if [ $rc -ne 1 ] || [[ $out != *"$expected"* ]]; then
    fail "installed xtas-workbench did not open the installed sample (exit $rc, expected \"$expected\"): $out"
fi

echo "test_install: OK ($prefix)"

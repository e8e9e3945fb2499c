#!/usr/bin/env bash
# The installed tree works on its own: `cmake --install BUILD --prefix P` puts the programs,
# the examples, the DTD and the desktop entry in place, and P/bin/roombots, run from another
# folder, finds its examples and reads them.
#   tests/app/test_install.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
share="$prefix/share/roombots-studio"
for f in bin/roombots share/roombots-studio/roombot_config.dtd \
    share/roombots-studio/catalog.xml share/roombots-studio/configs/quadruped.xml \
    share/doc/roombots-studio/README.md share/doc/roombots-studio/LICENSE; do
    [ -e "$prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
cd /
"$prefix/bin/roombots" --version | grep -q '^roombots [0-9]' || { echo "no version"; exit 1; }
help=$("$prefix/bin/roombots" --help)
echo "$help" | grep -qF "Example robots: $share/configs" ||
    { echo "the installed roombots does not find its examples:"; echo "$help"; exit 1; }
echo "$help" | grep -qF "File format: $share/roombot_config.dtd" ||
    { echo "the installed roombots does not find the DTD"; exit 1; }
"$prefix/bin/roombots" validate "$share/configs/"*.xml
if [ -x "$prefix/bin/roombots-studio" ]; then
    [ -e "$prefix/share/applications/roombots-studio.desktop" ] || { echo "no desktop entry"; exit 1; }
    QT_QPA_PLATFORM=offscreen "$prefix/bin/roombots-studio" --version | grep -q 'Roombots Studio'
fi
echo "installed tree OK: $prefix"

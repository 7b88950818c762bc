#!/bin/sh
# test_install.sh BUILD_DIR SOURCE_DIR — installs the build into a temporary
# root (meson install --destdir), then, as a user of the installed library
# would: builds tests/install/external_program.c with nothing but
# `pkg-config --cflags --libs dropref` (shared) and against libdropref.a
# (static), runs both, and checks that exactly include/dropref/*.h were
# installed and that libdropref.so exports exactly the functions those
# headers declare.
set -eu
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
root="$tmp/root"
fail=0
# The build's compiler and, for a sanitized build, its runtime flags.
cc=${CC:-cc}
extra_cflags=${EXTRA_CFLAGS:-}

meson install -C "$build" --no-rebuild --quiet --destdir "$root" >"$tmp/install.log" 2>&1 ||
    { cat "$tmp/install.log"; echo "FAIL: meson install"; exit 1; }

pc=$(find "$root" -name dropref.pc | head -n 1)
[ -n "$pc" ] || { echo "FAIL: no dropref.pc installed"; exit 1; }
export PKG_CONFIG_SYSROOT_DIR="$root"
export PKG_CONFIG_PATH="$(dirname "$pc")"
echo "pkg-config --cflags --libs dropref: $(pkg-config --cflags --libs dropref)"
libdir=$(pkg-config --variable=libdir dropref)
includedir=$(pkg-config --variable=includedir dropref)

# (With PKG_CONFIG_SYSROOT_DIR, pkg-config already prefixes the root.)

# Shared: only what pkg-config says.
$cc -std=c11 -Wall -Wextra -Werror $extra_cflags $(pkg-config --cflags dropref) \
    "$src/tests/install/external_program.c" -o "$tmp/external_shared" \
    $(pkg-config --libs dropref) -lm
LD_LIBRARY_PATH="$libdir" "$tmp/external_shared" || fail=1
ldd "$tmp/external_shared" 2>/dev/null | grep -q "libdropref.so" ||
    { echo "FAIL: the shared build does not use libdropref.so"; fail=1; }

# Static: libdropref.a and what `pkg-config --static` adds.
static_libs=$(pkg-config --static --libs dropref | sed 's/-ldropref//')
$cc -std=c11 -Wall -Wextra -Werror $extra_cflags $(pkg-config --cflags dropref) \
    "$src/tests/install/external_program.c" -o "$tmp/external_static" \
    "$libdir/libdropref.a" $static_libs
"$tmp/external_static" || fail=1

# The installed headers are exactly the public ones.
installed=$(cd "$includedir" && find . -type f | sort | tr '\n' ' ')
expected=$(cd "$src/include" && find . -type f | sort | tr '\n' ' ')
echo "installed headers: $installed"
[ "$installed" = "$expected" ] ||
    { echo "FAIL: installed headers differ from include/: expected $expected"; fail=1; }

# The shared library exports the declared functions and nothing else.
nm -D --defined-only "$libdir/libdropref.so" | awk '$2 ~ /^[TDBR]$/ {sub(/@.*/, "", $3); print $3}' | sort >"$tmp/exported"
python3 "$src/src/library/public_symbols.py" --out "$tmp/declared.map" "$src"/include/dropref/*.h
sed -n 's/^    \(dr_[A-Za-z0-9_]*\);$/\1/p' "$tmp/declared.map" | sort >"$tmp/declared"
echo "exported functions: $(wc -l <"$tmp/exported"), declared in include/dropref: $(wc -l <"$tmp/declared")"
if ! diff "$tmp/declared" "$tmp/exported" >"$tmp/symbols.diff"; then
    echo "FAIL: exported symbols differ from the declared ones (< declared only, > exported only):"
    cat "$tmp/symbols.diff"
    fail=1
fi
[ "$fail" -eq 0 ] && echo "install: ok" || echo "install: FAILED"
exit "$fail"

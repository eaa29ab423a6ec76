#!/usr/bin/env bash
# Builds relief for Windows (x86_64-pc-windows-gnu with MinGW) and runs relief.exe under
# Wine on a private Xvfb and a private WINEPREFIX: --version, a headless `shot` compared
# with the Linux render, `check` (Windows paths, true lines, CRLF files), `test` on a few
# scene scripts, a grading run whose hung workspace --timeout ends, and the real window
# (drawn, quits on q). Every check prints PASS or FAIL; the exit code is 1 if one failed.
# See docs/windows.md.
#
#   bash .ci/windows-wine.sh                             # build, then the checks
#   RELIEF_WINE_PROFILE=release bash .ci/windows-wine.sh # the exe users get
#   RELIEF_WINE_BUILD_ONLY=1 bash .ci/windows-wine.sh    # install and build, no checks
#   RELIEF_LINUX=target/debug/relief bash .ci/windows-wine.sh   # that Linux relief, as built
#
# .ci/run builds first, in its own CARGO_TARGET_DIR while the Linux tests run, then runs the
# checks with RELIEF_LINUX set to the relief `cargo test` built.
#
# The default is a debug build: it takes less than half the time of a release build from
# clean (the host's build scripts and proc macros are shared with cargo test's build), and
# the checks pass and take as long with either (docs/windows.md). What they look for (the
# exe loads, WGL contexts, Windows paths, CRLF) does not depend on the optimisation level.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
TRIPLE=x86_64-pc-windows-gnu
PROFILE=${RELIEF_WINE_PROFILE:-debug}
[ "$PROFILE" != dev ] || PROFILE=debug   # cargo's dev profile builds into debug/
TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
[[ $TARGET_DIR = /* ]] || TARGET_DIR=$ROOT/$TARGET_DIR
OUT=$TARGET_DIR/$TRIPLE/$PROFILE
EXE=$OUT/relief.exe
WORK=$TARGET_DIR/wine            # prefix, scratch workspaces, the PNGs the checks write
# The scene scripts `relief.exe test` runs: fast ones that cover probes and asserts, every
# function, texture files, stereo and captions (egui's fonts).
SCENES=(e01_default e03_functions e07_textures e12_stereo timeline_captions)

# --- timing and reporting --------------------------------------------------------------------
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
TIMES=()
FAILED=()
timed_phase() { TIMES+=("$(printf '%-42s %6s s' "$1" "$2")"); }
say() { echo "windows-wine: $*"; }
summary() {
    echo "windows-wine: time per phase"
    for t in "${TIMES[@]}"; do echo "    $t"; done
}

# Runs a check function; prints PASS or FAIL with its time and keeps going.
check() {
    local name=$1 t
    shift
    t=$(now)
    if "$@"; then
        echo "PASS $name ($(secs "$t") s)"
    else
        echo "FAIL $name ($(secs "$t") s)"
        FAILED+=("$name")
    fi
    timed_phase "check: $name" "$(secs "$t")"
}

# --- 1. install what is missing --------------------------------------------------------------
t=$(now)
# wine64 runs the exe; its opengl32 draws through the host's GLX, so Mesa's GL drivers too,
# and its X11 driver loads the X extension libraries that libwine only recommends.
need=()
for pkg in gcc-mingw-w64-x86-64 wine64 libgl1 libglx-mesa0 libgl1-mesa-dri \
    libxrender1 libxrandr2 libxi6 libxcursor1 libxcomposite1 libxinerama1 libxfixes3 libxxf86vm1 \
    xvfb xdotool imagemagick; do
    dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
    say "installing ${need[*]}"
    sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    export DEBIAN_FRONTEND=noninteractive
    "${sudo[@]}" apt-get update -qq
    "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
rustup target list --installed | grep -qx "$TRIPLE" || rustup target add "$TRIPLE"
# Debian installs the loader as /usr/lib/wine/wine64 and no `wine64` on PATH.
WINE=$(command -v wine64 || true)
[ -n "$WINE" ] || WINE=/usr/lib/wine/wine64
WINESERVER=$(command -v wineserver || true)
[ -n "$WINESERVER" ] || WINESERVER=/usr/lib/wine/wineserver
[ -x "$WINE" ] && [ -x "$WINESERVER" ] || { say "no wine64/wineserver after installing wine64"; exit 2; }
timed_phase install "$(secs "$t")"

# --- 2. build --------------------------------------------------------------------------------
# Test binaries that make WGL contexts in-process, on libtest's threads, several at once:
# the hidden-window backend per thread (tests/contexts.rs makes and drops a hundred;
# tests/it/checklist.rs runs checks on the checklist's worker thread), and the renderer through
# it. Always the debug profile (that of cargo test). Integration tests
# build relief.exe too, into the same place `cargo build` would, so in the debug profile
# this one build gives both (a separate `cargo build` would compile the dependencies again
# with other features).
t=$(now)
# The binaries: tests/contexts.rs and tests/it/, of which only these modules run (libtest
# name filters).
GL_TESTS=(contexts it)
GL_MODULES=(checklist:: render:: stats::)
test_flags=()
for name in "${GL_TESTS[@]}"; do test_flags+=(--test "$name"); done
mapfile -t TEST_EXES < <(cargo test --quiet --target "$TRIPLE" --no-run "${test_flags[@]}" \
    --message-format=json | sed -n 's/.*"executable":"\([^"]*\/deps\/[^"]*\)".*/\1/p')
if [ "$PROFILE" != debug ]; then
    cargo build --quiet --profile "$PROFILE" --target "$TRIPLE" --bin relief
fi
[ -x "$EXE" ] || [ -f "$EXE" ] || { say "no $EXE after the build"; exit 2; }
timed_phase "build relief.exe ($PROFILE) + GL test binaries" "$(secs "$t")"
t=$(now)
# Rust's std imports ProcessPrng from bcryptprimitives.dll, which Wine 8 lacks; our stub
# forwards it to RtlGenRandom (see the comment in the C file). The loader looks beside the
# exe first.
x86_64-w64-mingw32-gcc -shared -O2 -Wall -o "$OUT/bcryptprimitives.dll" \
    .ci/windows/bcryptprimitives.c -ladvapi32
# The test binaries live in deps/ of the debug profile.
mkdir -p "$TARGET_DIR/$TRIPLE/debug/deps"
cp "$OUT/bcryptprimitives.dll" "$TARGET_DIR/$TRIPLE/debug/deps/"
# The Linux relief renders the reference frames the Windows shot is compared with. Built as
# an integration test's binary, with the features `cargo test` unifies, so after `cargo test`
# in .ci/run it is already there (a plain `cargo build --bin relief` rebuilt dependencies
# with other features and relinked it: 40 s).
if [ -n "${RELIEF_LINUX:-}" ]; then
    LINUX_RELIEF=$(realpath "$RELIEF_LINUX")
else
    cargo test --quiet --no-run --test it
    LINUX_RELIEF=$TARGET_DIR/debug/relief
fi
[ -x "$LINUX_RELIEF" ] || { say "no Linux relief at $LINUX_RELIEF"; exit 2; }
timed_phase "build stub DLL + Linux relief" "$(secs "$t")"
if [ -n "${RELIEF_WINE_BUILD_ONLY:-}" ]; then
    say "built (RELIEF_WINE_BUILD_ONLY): $EXE and ${#TEST_EXES[@]} test binaries"
    exit 0
fi

# Nothing below builds; relief itself reads CARGO_TARGET_DIR (where `relief test` writes its
# failure images), and the checks expect its default, target/ in the working directory.
unset CARGO_TARGET_DIR

# --- 3. Xvfb and the Wine prefix ---------------------------------------------------------------
t=$(now)
mkdir -p "$WORK"
XVFB_PID=
WINDOW_PID=
cleanup() {
    local rc=$?
    [ -z "$WINDOW_PID" ] || kill "$WINDOW_PID" 2>/dev/null || true
    # Stops this prefix's wineserver and every Wine process of it (only ours: the prefix is ours).
    [ -z "${WINEPREFIX:-}" ] || "$WINESERVER" -k 2>/dev/null || true
    [ -z "$XVFB_PID" ] || kill "$XVFB_PID" 2>/dev/null || true
    [ ${#TIMES[@]} -eq 0 ] || summary
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A free display from :200 up (tests/it/e2e/ uses :90 and up); -displayfd says when it is ready.
for n in $(seq 200 299); do
    [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] && continue
    : > "$WORK/xvfb.ready"
    Xvfb ":$n" -displayfd 3 -nolisten tcp -noreset -screen 0 1280x800x24 -dpi 96 \
        3>"$WORK/xvfb.ready" >/dev/null 2>&1 &
    XVFB_PID=$!
    for _ in $(seq 100); do
        [ -s "$WORK/xvfb.ready" ] && break
        kill -0 "$XVFB_PID" 2>/dev/null || break
        sleep 0.1
    done
    [ "$(tr -d '\n' < "$WORK/xvfb.ready")" = "$n" ] && break
    kill "$XVFB_PID" 2>/dev/null || true
    XVFB_PID=
done
[ -n "$XVFB_PID" ] || { say "cannot start Xvfb on any display :200-:299"; exit 2; }
export DISPLAY=":$n"

# Quiet, except for the loader saying which DLL or import is missing.
export WINEPREFIX=$WORK/prefix WINEARCH=win64 WINEDEBUG=-all,err+module
# No Mono or Gecko install dialogs: relief needs neither.
export WINEDLLOVERRIDES="mscoree,mshtml="
# A prefix made by this Wine is reused; another Wine's is made anew.
stamp="$("$WINE" --version 2>/dev/null || echo unknown)"
if [ "$(cat "$WORK/prefix.stamp" 2>/dev/null)" != "$stamp" ]; then
    rm -rf "$WINEPREFIX" "$WORK/prefix.stamp"
    # 64-bit only: wineboot's note that the 32-bit rundll32 is missing is expected.
    "$WINE" wineboot -i >"$WORK/wineboot.log" 2>&1 || { cat "$WORK/wineboot.log"; exit 2; }
    "$WINESERVER" -w
    echo "$stamp" > "$WORK/prefix.stamp"
    prefix_note="new prefix"
else
    prefix_note="prefix reused"
fi
# Wine's own system folder gets the ProcessPrng stub too, so that an exe away from $OUT (the
# archive layout below, which ships without it: Windows has the real DLL) finds it.
cp "$OUT/bcryptprimitives.dll" "$WINEPREFIX/drive_c/windows/system32/"
timed_phase "Xvfb + Wine prefix ($prefix_note)" "$(secs "$t")"
say "$stamp, DISPLAY=$DISPLAY, WINEPREFIX=$WINEPREFIX, $EXE"

# Runs relief.exe with a time limit (a hung Wine must not hang CI).
wrelief() { timeout 300 "$WINE" "$EXE" "$@"; }

# --- 4. the checks ---------------------------------------------------------------------------
check_version() {
    local out want
    # The version from Cargo.toml and the commit build.rs stamped in (docs/windows.md).
    want="relief $(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)"
    want="$want ($(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown commit))"
    out=$(wrelief --version) || return 1
    echo "    $out"
    [ "$out" = "$want" ] || { echo "    expected \"$want\""; return 1; }
}

# Writes a test script that screenshots a scene as "frame" and makes PNG its golden, so the
# Linux relief compares its own render with PNG by relief's golden tolerance.
golden_case() {
    local dir=$1 name=$2 body=$3 png=$4
    mkdir -p "$dir/golden/$name"
    printf '%s\nscreenshot("frame");\n' "$body" > "$dir/$name.rhai"
    cp "$png" "$dir/golden/$name/frame.png"
}

check_shot() {
    local dir=$WORK/shot layout
    rm -rf "$dir" && mkdir -p "$dir/empty" || return 1
    # The Windows release archive's layout (dist's relief-<target>.zip: relief.exe, README.md,
    # LICENSE, opengl.md; docs/ci.md, "Release archives"), from the mingw build, run from an
    # empty folder:
    # no shaders/, scripts/ or textures/ near it, so the embedded ones draw. Without an EGL
    # device (as under Wine) relief falls back to WGL on a hidden window by itself.
    layout=$dir/relief-$TRIPLE
    mkdir -p "$layout" && cp "$EXE" README.md LICENSE docs/opengl.md "$layout/" || return 1
    (cd "$dir/empty" && timeout 300 "$WINE" "$layout/relief.exe" shot -o win.png) || return 1
    if [ "$(ls "$dir/empty")" != win.png ]; then
        echo "    the shot left more than win.png in its folder: $(ls "$dir/empty" | tr '\n' ' ')"
        return 1
    fi
    golden_case "$dir" default '// the default scene' "$dir/empty/win.png"
    # The control: a different scene against the same PNG must fail, or the comparison
    # proves nothing.
    golden_case "$dir" control 'set("function", "sombrero");' "$dir/empty/win.png"
    (cd "$dir" && "$LINUX_RELIEF" test default.rhai) | sed 's/^/    /' || return 1
    if (cd "$dir" && "$LINUX_RELIEF" test control.rhai >control.log 2>&1); then
        echo "    the control (another scene) matched the Windows shot too: the comparison is blind"
        return 1
    fi
    echo "    control: the sombrero scene does not match the Windows shot (as it should not)"
}

# relief check on a workspace with an error appended to surface.frag: the Windows path, the
# error's true line, exit 1. Then the same with every file in CRLF, as git's autocrlf checks
# them out on Windows: same line, still one error.
check_check() {
    local dir=$WORK/check line out rc want
    rm -rf "$dir" && mkdir -p "$dir" || return 1
    (cd "$dir" && wrelief init lab >/dev/null) || return 1
    printf 'oops\n' >> "$dir/lab/shaders/surface.frag"
    line=$(wc -l < "$dir/lab/shaders/surface.frag")
    want="lab\\shaders\\surface.frag:$line:1: error: "
    for eol in LF CRLF; do
        if [ "$eol" = CRLF ]; then
            find "$dir/lab/shaders" "$dir/lab/scripts" -type f -exec sed -i 's/$/\r/' {} +
        fi
        rc=0
        out=$(cd "$dir" && wrelief check --root lab 2>&1) || rc=$?
        echo "$out" | sed "s/^/    $eol: /"
        [ "$rc" -eq 1 ] || { echo "    $eol: exit $rc, expected 1"; return 1; }
        grep -qF "$want" <<<"$out" || { echo "    $eol: no line starting \"$want\""; return 1; }
        grep -q '^relief check: .* 1 error(s)$' <<<"$out" || { echo "    $eol: expected exactly 1 error"; return 1; }
    done
}

check_test() {
    local args=() s out rc=0 dir=$WORK/test-control want
    for s in "${SCENES[@]}"; do args+=("tests/scenes/$s.rhai"); done
    out=$(wrelief test "${args[@]}" 2>&1) || rc=$?
    echo "$out" | sed 's/^/    /'
    [ "$rc" -eq 0 ] && grep -qx "${#SCENES[@]} passed, 0 failed" <<<"$out" || return 1
    # The control: e01_default against another scene's golden must fail, and name the
    # images it left with Windows paths.
    rm -rf "$dir" && mkdir -p "$dir/golden/e01_default" || return 1
    cp tests/scenes/e01_default.rhai "$dir/"
    cp tests/scenes/golden/e11_z_scale/*.png "$dir/golden/e01_default/default.png"
    rc=0
    out=$(cd "$dir" && wrelief test e01_default.rhai 2>&1) || rc=$?
    want='target\relief-test\e01_default\default.actual.png'
    if [ "$rc" -ne 1 ] || ! grep -qF "$want" <<<"$out" \
        || [ ! -s "$dir/target/relief-test/e01_default/default.actual.png" ]; then
        echo "$out" | sed 's/^/    control: /'
        echo "    control: expected exit 1 naming $want (exit $rc)"
        return 1
    fi
    echo "    control: e01_default against another scene's golden fails, naming $want"
}

window_steps() {
    local dir=$WORK/window wid= rc=0 colours
    rm -rf "$dir" && mkdir -p "$dir" || return 1
    "$WINE" "$EXE" >"$dir/stdout.log" 2>"$dir/stderr.log" &
    WINDOW_PID=$!
    for _ in $(seq 120); do
        wid=$(xdotool search --onlyvisible --pid "$WINDOW_PID" --name '^relief' 2>/dev/null | head -1 || true)
        [ -n "$wid" ] && break
        kill -0 "$WINDOW_PID" 2>/dev/null || break
        sleep 0.5
    done
    [ -n "$wid" ] || { echo "    no relief window appeared"; return 1; }
    # The first frames JIT-compile the shaders: poll (up to 30 s) until the picture is not
    # blank and holds still for two grabs in a row.
    local prev= cur
    for _ in $(seq 60); do
        sleep 0.5
        import -window "$wid" "$dir/window.png" 2>/dev/null || continue
        colours=$(identify -format '%k' "$dir/window.png" 2>/dev/null || echo 0)
        [ "$colours" -gt 100 ] || { prev=; continue; }
        cur=$(md5sum < "$dir/window.png")
        [ "$cur" = "$prev" ] && break
        prev=$cur
    done
    colours=$(identify -format '%k' "$dir/window.png" 2>/dev/null || echo 0)
    echo "    window $wid: $(identify -format '%wx%h' "$dir/window.png"), $colours colours"
    # Not blank, and the frame the Linux headless render makes of the same scene.
    [ "$colours" -gt 100 ] || { echo "    the window looks blank"; return 1; }
    golden_case "$dir" window '// the default scene' "$dir/window.png"
    (cd "$dir" && "$LINUX_RELIEF" test window.rhai) | sed 's/^/    /' || return 1
    xdotool windowfocus --sync "$wid" && xdotool key q || return 1
    for _ in $(seq 60); do
        kill -0 "$WINDOW_PID" 2>/dev/null || break
        sleep 0.5
    done
    if kill -0 "$WINDOW_PID" 2>/dev/null; then
        echo "    q did not close the window within 30 s"
        return 1
    fi
    wait "$WINDOW_PID" || rc=$?
    WINDOW_PID=
    echo "    q: exit $rc"
    [ "$rc" -eq 0 ]
}

# Each GL test binary in-process under Wine: libtest runs its tests on threads of their own,
# side by side, each making its own WGL context(s). No EGL under Wine, so relief takes the
# hidden-window backend by itself.
check_gl_tests() {
    local exe out rc ok=0 filters
    [ ${#TEST_EXES[@]} -eq ${#GL_TESTS[@]} ] || { echo "    expected ${#GL_TESTS[@]} test binaries, got ${#TEST_EXES[@]}"; return 1; }
    for exe in "${TEST_EXES[@]}"; do
        rc=0
        filters=()
        case $(basename "$exe") in it-*) filters=("${GL_MODULES[@]}") ;; esac
        out=$(timeout 600 "$WINE" "$exe" --test-threads 4 "${filters[@]}" 2>&1) || rc=$?
        echo "    $(basename "$exe"): $(grep '^test result' <<<"$out" || echo "exit $rc")"
        if [ "$rc" -ne 0 ] || ! grep -q '^test result: ok' <<<"$out"; then
            echo "$out" | tail -40 | sed 's/^/      /'
            ok=1
        fi
    done
    return $ok
}

# Grading under Windows: two workspaces in child processes of relief.exe, one whose fragment
# shader compiles for minutes. --timeout must end that child (TerminateProcess) and fail the
# hung workspace's scripts, one line each, while the good one passes. The constant is new
# each run so that Mesa's disk cache cannot hide the compile.
check_isolation() {
    local dir=$WORK/isolation out rc=0 t0 took nonce
    rm -rf "$dir" && mkdir -p "$dir" || return 1
    (cd "$dir" && wrelief init good >/dev/null && wrelief init hung >/dev/null) || return 1
    nonce=$(date +%N)
    perl -0pi -e 's/void main\(\)/float big[200000];\nvoid main()/;
        s/\}\s*\z/    for (int i = 0; i < 200000; i++) big[i] = float(i) * 0.'"$nonce"';\n    if (big[int(gl_FragCoord.x)] < -1.0) discard;\n}\n/' \
        "$dir/hung/shaders/surface.frag"
    t0=$(now)
    out=$(cd "$dir" && wrelief test --timeout 5 --root good --root hung \
        "$ROOT/tests/scenes/e01_default.rhai" 2>&1) || rc=$?
    took=$(secs "$t0")
    echo "$out" | sed 's/^/    /'
    echo "    exit $rc in $took s"
    [ "$rc" -eq 1 ] || { echo "    expected exit 1"; return 1; }
    grep -q '^ok .*e01_default' <<<"$out" || { echo "    the good workspace did not pass"; return 1; }
    grep -q 'timed out after 5 s in .*e01_default.rhai' <<<"$out" \
        || { echo "    no 'timed out after 5 s' line for the hung workspace"; return 1; }
    grep -qx '1 passed, 1 failed' <<<"$out" || { echo "    expected 1 passed, 1 failed"; return 1; }
    awk -v t="$took" 'BEGIN { exit !(t < 90) }' || { echo "    took $took s"; return 1; }
}

# The window from start to q; on failure, what relief said.
check_window() {
    window_steps && return 0
    sed 's/^/    relief stderr: /' "$WORK/window/stderr.log" 2>/dev/null || true
    return 1
}

check "relief.exe --version" check_version
check "relief.exe shot from the archive layout, in an empty folder = Linux render" check_shot
check "relief.exe check (Windows paths)" check_check
check "relief.exe test (${#SCENES[@]} scenes)" check_test
check "relief.exe test: a hung workspace times out alone" check_isolation
check "relief.exe window + q" check_window
check "GL test binaries in-process (contexts, it: ${GL_MODULES[*]})" check_gl_tests

if [ ${#FAILED[@]} -gt 0 ]; then
    say "${#FAILED[@]} check(s) failed: ${FAILED[*]} (files in $WORK)"
    exit 1
fi
say "all checks passed (files in $WORK)"

#!/usr/bin/env bash
# Native window check: runs the real `dp-lab` binary in a virtual X server (Xvfb) with Mesa's
# software OpenGL (llvmpipe), takes a screenshot of the whole screen and checks that a window was
# drawn (not a blank screen). Kills the app and the X server at the end, whatever happens.
#
#   scripts/window-check.sh                       build target/debug/dp-lab (cargo test's), check
#   WINDOW_CHECK_PROFILE=release ...              check the release build instead
#   UPDATE_SCREENSHOTS=1 scripts/window-check.sh  also write assets/screenshot-native.png
#   WINDOW_CHECK_WAIT=8 ...                       seconds to let the app run before the shot
#   WINDOW_CHECK_SPEED=100 ...                    simulation speed (DP_LAB_SPEED: 0, 1, 10, 100, max)
#   WINDOW_CHECK_SOAK_S=60 ...                    seconds of resident-memory samples at maximum speed
#
# Then a second run at maximum speed (DP_LAB_SPEED=max, DP_LAB_FRAME_STATS=1): its frame-stats
# lines must show simulated time advancing, and once the history ring is full (65 536 samples)
# and 10 s more, the process's resident memory (VmRSS) is sampled every 5 s for
# WINDOW_CHECK_SOAK_S seconds: more than 10 % growth of the steady state (the largest of the last
# three samples against the largest of the first three) fails. (About 85 s.)
#
# Writes web/out/native.png, web/out/native.log (the app's stderr), web/out/native-max.log (the
# second run's) and web/out/native-rss.tsv (seconds, VmRSS kB).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

say() { printf '\033[1m[window-check]\033[0m %s\n' "$*" >&2; }
fail() {
  printf '\033[1;31m[window-check] FAILED:\033[0m %s\n' "$*" >&2
  exit 1
}

WAIT="${WINDOW_CHECK_WAIT:-8}"
# By default the binary that `cargo test` builds for the integration tests (the test profile,
# opt-level 3, no LTO, in `debug/`), so CI pays no second build of the whole egui stack for the
# same code: a release build is 6 min cold on 2 cores, and even `cargo build --profile test`
# rebuilds it, since without the dev-dependencies egui's features resolve differently.
PROFILE="${WINDOW_CHECK_PROFILE:-test}"
case "$PROFILE" in
  test) PROFILE_DIR=debug ;;
  *) PROFILE_DIR="$PROFILE" ;;
esac
BIN="${CARGO_TARGET_DIR:-target}/$PROFILE_DIR/dp-lab"
OUT=web/out
mkdir -p "$OUT"

for tool in Xvfb import identify; do
  command -v "$tool" >/dev/null 2>&1 || fail "\`$tool\` is missing: run scripts/install-tools.sh (apt: xvfb imagemagick)"
done

# Cargo rebuilds only what changed (a second or so when the binary is up to date).
if [ "$PROFILE" = test ]; then
  # Up to date after `cargo test` (then this is a no-op that re-links the binary in place).
  say "cargo test --no-run --test native (builds $BIN)"
  cargo test --no-run --test native
else
  say "cargo build --profile $PROFILE --bin dp-lab"
  cargo build --profile "$PROFILE" --bin dp-lab
fi

# A free display: the first :N from 99 up with no X lock file and no socket.
display=""
for n in $(seq 99 140); do
  if [ ! -e "/tmp/.X$n-lock" ] && [ ! -e "/tmp/.X11-unix/X$n" ]; then
    display=":$n"
    break
  fi
done
[ -n "$display" ] || fail "no free X display between :99 and :140"

xvfb_pid=""
app_pid=""
cleanup() {
  if [ -n "$app_pid" ]; then
    kill "$app_pid" 2>/dev/null || true
    wait "$app_pid" 2>/dev/null || true
  fi
  if [ -n "$xvfb_pid" ]; then
    kill "$xvfb_pid" 2>/dev/null || true
    wait "$xvfb_pid" 2>/dev/null || true
  fi
}
trap cleanup EXIT

# The screen is larger than the 1280x800 window, which opens at (0, 0) (there is no window
# manager): X puts the pointer at the centre of the screen, so it sits outside the window and
# no hover tooltip shows in the picture. The screenshot is cropped to the window.
say "Xvfb $display (2600x1700x24; the window is 1280x800 at the top left)"
Xvfb "$display" -screen 0 2600x1700x24 -nolisten tcp -noreset >"$OUT/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 50); do
  [ -e "/tmp/.X11-unix/X${display#:}" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || fail "Xvfb did not start: $(cat "$OUT/xvfb.log")"
  sleep 0.1
done
[ -e "/tmp/.X11-unix/X${display#:}" ] || fail "Xvfb did not open $display in 5 s"

# Mesa llvmpipe (software OpenGL); no Wayland, so winit uses X11. A fresh config dir, so that the
# saved state of a developer's own runs does not change what is drawn. At 100× with a 300 s
# plot window the picture shows the run well past the corrector's switch at 200 s.
config_dir="$(mktemp -d /tmp/dp-lab-window-check.XXXXXX)"
say "running $BIN for ${WAIT} s"
env -u WAYLAND_DISPLAY DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 XDG_CONFIG_HOME="$config_dir" \
  XDG_DATA_HOME="$config_dir" HOME="$config_dir" RUST_LOG="${RUST_LOG:-warn}" \
  DP_LAB_SPEED="${WINDOW_CHECK_SPEED:-100}" DP_LAB_WINDOW=300 \
  timeout 120 "$BIN" >"$OUT/native.log" 2>&1 &
app_pid=$!

sleep "$WAIT"
if ! kill -0 "$app_pid" 2>/dev/null; then
  wait "$app_pid" 2>/dev/null && code=0 || code=$?
  app_pid=""
  tail -n 30 "$OUT/native.log" >&2
  fail "dp-lab exited (code $code) within ${WAIT} s instead of showing its window (log above, in $OUT/native.log)"
fi

DISPLAY="$display" import -window root -crop 1280x800+0+0 +repage "$OUT/native.png"
colours="$(identify -format '%k' "$OUT/native.png")"
std="$(identify -format '%[fx:int(1000*standard_deviation)]' "$OUT/native.png")"
size="$(identify -format '%wx%h' "$OUT/native.png")"
say "screenshot $OUT/native.png: $size, $colours colours, standard deviation $std/1000"

# The app only; the X server stays for the second run.
kill "$app_pid" 2>/dev/null || true
wait "$app_pid" 2>/dev/null || true
app_pid=""

# A blank screen (no window drawn) is one colour with no spread; the app's UI has thousands.
[ "$colours" -ge 64 ] || fail "the screen has only $colours colours: no window was drawn (see $OUT/native.png, $OUT/native.log)"
[ "$std" -ge 30 ] || fail "the screen is almost uniform (standard deviation $std/1000): no window was drawn"
if grep -qi "panicked" "$OUT/native.log"; then
  fail "dp-lab panicked (see $OUT/native.log)"
fi
if [ "${UPDATE_SCREENSHOTS:-0}" = 1 ]; then
  cp "$OUT/native.png" assets/screenshot-native.png
  say "updated assets/screenshot-native.png"
fi
say "ok: the native window was drawn"

# --- second run: maximum speed, frame stats and resident memory ---------------------------------
SOAK="${WINDOW_CHECK_SOAK_S:-60}"
say "running $BIN at maximum speed with frame stats, then VmRSS every 5 s for ${SOAK} s"
env -u WAYLAND_DISPLAY DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 XDG_CONFIG_HOME="$config_dir" \
  XDG_DATA_HOME="$config_dir" HOME="$config_dir" RUST_LOG="${RUST_LOG:-warn}" \
  DP_LAB_SPEED=max DP_LAB_WINDOW=300 DP_LAB_FRAME_STATS=1 \
  timeout $((SOAK + 100)) "$BIN" >"$OUT/native-max.log" 2>&1 &
app_pid=$!

# The dp-lab process is the child of `timeout`.
pid=""
for _ in $(seq 50); do
  pid="$(awk '{print $1}' "/proc/$app_pid/task/$app_pid/children" 2>/dev/null || true)"
  [ -n "$pid" ] && break
  sleep 0.1
done
[ -n "$pid" ] || fail "cannot find the dp-lab process (child of timeout, pid $app_pid)"

# Stats lines come every 300 frames; the ring is full after 65 536 steps (< 1 s at max speed).
deadline=$((SECONDS + 45))
until grep -q " 65536 samples in history" "$OUT/native-max.log"; do
  kill -0 "$pid" 2>/dev/null || {
    tail -n 30 "$OUT/native-max.log" >&2
    fail "dp-lab exited at maximum speed (log above, in $OUT/native-max.log)"
  }
  [ "$SECONDS" -lt "$deadline" ] || fail "no frame-stats line with a full history (65536 samples) within 45 s (see $OUT/native-max.log)"
  sleep 1
done

# Sampling starts 10 s after the ring fills (egui's and the plots' caches are still filling), and
# takes a sample every 5 s: the RSS swings between about 137 and 152 MiB (seen here), and with
# one sample every 10 s a 30 s soak compared one early sample with one late one, which such a
# swing alone could fail.
sleep 10
: >"$OUT/native-rss.tsv"
t_rss=$SECONDS
for i in $(seq 0 $((SOAK / 5))); do
  [ "$i" -eq 0 ] || sleep 5
  kill -0 "$pid" 2>/dev/null || fail "dp-lab exited during the memory samples (see $OUT/native-max.log)"
  rss_kb="$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status")"
  printf '%d\t%s\n' $((SECONDS - t_rss)) "$rss_kb" >>"$OUT/native-rss.tsv"
done
kill "$app_pid" 2>/dev/null || true
wait "$app_pid" 2>/dev/null || true
app_pid=""

if grep -qi "panicked" "$OUT/native-max.log"; then
  fail "dp-lab panicked at maximum speed (see $OUT/native-max.log)"
fi

# Frame stats: at least two lines, simulated time strictly increasing from line to line.
grep "frame stats" "$OUT/native-max.log" | sed 's/^/[window-check] /' >&2
awk '
  /frame stats/ {
    if (match($0, /t = [0-9.]+ s/)) {
      t = substr($0, RSTART + 4, RLENGTH - 6) + 0
      n += 1
      if (n > 1 && t <= prev) { bad = bad sprintf(" line %d: t = %s s after %s s;", n, t, prev) }
      if (n == 1) first = t
      prev = t
    }
  }
  END {
    if (n < 2) { printf "only %d frame-stats line(s) with a time: need two to see time advance\n", n; exit 1 }
    if (bad != "") { printf "simulated time does not advance between frame-stats lines:%s\n", bad; exit 1 }
    printf "simulated time advances over %d frame-stats lines: t = %s s -> %s s\n", n, first, prev
  }' "$OUT/native-max.log" >"$OUT/native-stats.txt" || fail "$(cat "$OUT/native-stats.txt")"
say "$(cat "$OUT/native-stats.txt")"

# Resident memory: RSS swings by ~15 MiB as the allocator and the GL driver reuse buffers, so
# compare the steady state, not one sample: the largest of the last three samples may exceed the
# largest of the first three (all taken with the history full for 10 s) by at most 10 %.
rss_report="$(awk '
  { n++; v[n] = $2; line = line sprintf(" %ds:%.1f", $1, $2 / 1024) }
  END {
    k = (n >= 6) ? 3 : 1
    for (i = 1; i <= k; i++) { if (v[i] > early) early = v[i]; if (v[n - i + 1] > late) late = v[n - i + 1] }
    growth = 100 * (late - early) / early
    printf "VmRSS MiB at max speed, history full:%s; max of the first %d %.1f, of the last %d %.1f MiB (%+.1f %%)\n", line, k, early / 1024, k, late / 1024, growth
    exit (growth > 10) ? 1 : 0
  }' "$OUT/native-rss.tsv")" || fail "resident memory grows by more than 10 %: $rss_report"
say "$rss_report"

cleanup
xvfb_pid=""
rm -rf "$config_dir"
say "ok: frame stats show time advancing and the resident memory stays flat"

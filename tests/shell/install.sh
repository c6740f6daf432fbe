#!/usr/bin/env bash
# make install DESTDIR=...: the binaries, the default configuration (the
# firmware's own parameter table, loadable by b21r-fw --config), the device
# environment file and the systemd unit, which systemd-analyze verify accepts
# (skipped, saying so, only where systemd-analyze is absent). A second
# install keeps an operator's edited configuration.
#
# make test runs it with B21R_BIN=<BUILD>/bin; the same BUILD is passed on,
# so nothing here depends on the default build directory.
set -euo pipefail
bin_dir=${B21R_BIN:-build/bin}
build=${bin_dir%/bin}
stage=$(mktemp -d /tmp/b21r-install-XXXXXX)
trap 'rm -rf "$stage"' EXIT
fail() { echo "install: $*" >&2; exit 1; }

# A make of our own: the parent's flags (its jobserver, -n, ...) stay out.
install_into() {
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s --no-print-directory BUILD="$build" DESTDIR="$1" install
}
install_into "$stage/root" >"$stage/install.log" 2>&1 || { cat "$stage/install.log"; fail "make install failed"; }

root=$stage/root
prefix=$root/usr/local
for binary in b21r-fw b21r-sim b21r-robot b21r-vision rflex-dump; do
    [ -x "$prefix/bin/$binary" ] || fail "$prefix/bin/$binary is missing or not executable"
done
conf=$prefix/etc/b21r/b21r-fw.conf
unit=$prefix/lib/systemd/system/b21r-fw.service
for file in "$conf" "$prefix/etc/b21r/b21r-fw.env" "$prefix/share/b21r/b21r-fw.conf" "$prefix/share/b21r/b21r-fw.env" "$unit"; do
    [ -f "$file" ] || fail "$file was not installed"
done

# The configuration is the parameter table's defaults: every key, and the
# firmware reads it back to the same values (so it cannot drift from the
# binary it configures).
fw=$prefix/bin/b21r-fw
"$fw" --print-config | cmp -s - "$conf" || fail "$conf is not what b21r-fw --print-config prints"
"$fw" --config "$conf" --print-config >"$stage/reloaded.conf" 2>"$stage/reload.err" ||
    { cat "$stage/reload.err"; fail "b21r-fw --config $conf refuses its own default configuration"; }
cmp -s "$conf" "$stage/reloaded.conf" || fail "loading $conf does not give back the defaults"
grep -q '^camera.theta_deg = 40$' "$conf" || fail "$conf lacks the thesis' camera tilt (camera.theta_deg = 40)"

# The unit: the robot's devices, the installed configuration, restarts.
grep -q '^ExecStart=/usr/local/bin/b21r-fw --serial ${B21R_SERIAL} .*--config /usr/local/etc/b21r/b21r-fw.conf$' "$unit" ||
    fail "ExecStart in $unit does not run the installed b21r-fw with the installed configuration"
grep -q '^Environment=B21R_SERIAL=/dev/ttyR0 ' "$unit" || fail "$unit does not default to the rFLEX on /dev/ttyR0"
grep -q '^Restart=on-failure$' "$unit" || fail "$unit does not restart on failure"
grep -q '^RestartSec=' "$unit" || fail "$unit has no RestartSec"
grep -q '^StartLimitBurst=' "$unit" || fail "$unit has no start limit"
grep -q '^EnvironmentFile=-/usr/local/etc/b21r/b21r-fw.env$' "$unit" || fail "$unit does not read the environment file"
if grep -q '@[A-Z]*@' "$unit"; then fail "$unit has unfilled placeholders"; fi

if command -v systemd-analyze >/dev/null 2>&1; then
    # verify checks that ExecStart's program exists, so the copy it checks
    # points into the stage; and it only warns (exit 0) about unknown keys or
    # bad values, so any word from it is a failure.
    mkdir -p "$stage/verify"
    sed -e "s|/usr/local/|$prefix/|g" "$unit" >"$stage/verify/b21r-fw.service"
    if ! systemd-analyze verify "$stage/verify/b21r-fw.service" >"$stage/verify.log" 2>&1 || [ -s "$stage/verify.log" ]; then
        cat "$stage/verify.log"
        fail "systemd-analyze verify rejects $unit"
    fi
else
    echo "install: systemd-analyze not found (Debian package systemd): the unit's verify check is skipped"
fi

# The installed b21r-sim finds the installed plot script (share/b21r beside
# its bin/): --out writes the three figures with no build tree to fall back on.
[ -x "$prefix/share/b21r/plot_run.py" ] || fail "$prefix/share/b21r/plot_run.py is missing or not executable"
env -u B21R_PLOT_SCRIPT "$prefix/bin/b21r-sim" tools/worlds/lab.world --known-start --max-time 2 --out "$stage/run" \
    >"$stage/run.log" 2>&1 || { cat "$stage/run.log"; fail "the installed b21r-sim --out failed"; }
for figure in trajectory.png navigation.png histogram_grid.png; do
    [ -s "$stage/run/$figure" ] || { cat "$stage/run.log"; fail "the installed b21r-sim --out wrote no $figure"; }
done

# A second install over the first keeps the edited configuration and says so.
echo "localize.settle_ms = 750" >>"$conf"
install_into "$root" >"$stage/install2.log" 2>&1 || { cat "$stage/install2.log"; fail "the second make install failed"; }
grep -q '^localize.settle_ms = 750$' "$conf" || fail "a second make install overwrote the edited $conf"
grep -q 'KEPT .*b21r-fw.conf' "$stage/install2.log" || fail "a second make install did not say it kept $conf"
echo "install: ok"

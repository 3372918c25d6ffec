#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# uml-run.sh - run a command on a machine that has a working vcan0 interface.
#
# Usage: tests/hil/uml-run.sh [--timeout SECONDS] -- COMMAND [ARGS...]
#
# If the host kernel supports vcan (vcan0 exists, or we are root and can
# create it) COMMAND runs directly on the host. Otherwise a User-Mode Linux
# kernel (Debian package user-mode-linux) is booted with the host root
# mounted as hostfs; COMMAND runs inside it, as root, in the current working
# directory, with vcan0 up.
#
# Environment passed into UML: PATH, BUILD, and every variable named in
# UML_PASS_ENV (space separated). COMMAND also sees UML_RUN_MODE=uml|host.
# Knobs: UML_FORCE=1 (use UML even if the host has vcan), UML_KERNEL (default
# linux.uml), UML_MODULES (module tree, default /usr/lib/uml/modules/<ver>),
# UML_MEM (default 256M), UML_KEEP=1 (keep the temp dir for debugging).
#
# Exit status: COMMAND's status; 124 on timeout (default 300 s, UML killed);
# 2 on usage errors or missing prerequisites; 125 if UML failed to produce
# a result (its console log tail is printed to stderr).
set -u

PKGS="user-mode-linux kmod can-utils iproute2"
prog=${0##*/}

usage() {
    echo "usage: $prog [--timeout SECONDS] -- COMMAND [ARGS...]" >&2
}

die() {  # die STATUS MESSAGE...
    local rc=$1; shift
    echo "$prog: error: $*" >&2
    exit "$rc"
}

timeout_s=300
while [ $# -gt 0 ]; do
    case $1 in
        --timeout) [ $# -ge 2 ] || { usage; exit 2; }; timeout_s=$2; shift 2 ;;
        --timeout=*) timeout_s=${1#*=}; shift ;;
        -h|--help) usage; exit 0 ;;
        --) shift; break ;;
        *) usage; exit 2 ;;
    esac
done
[ $# -gt 0 ] || { usage; exit 2; }
case $timeout_s in ''|*[!0-9]*|0) die 2 "--timeout needs a positive integer, got '$timeout_s'" ;; esac

# Tools like ip/insmod live in sbin, which a non-root PATH may lack.
sbin_path=$PATH
for d in /usr/local/sbin /usr/sbin /sbin; do
    case ":$sbin_path:" in *":$d:"*) ;; *) sbin_path="$sbin_path:$d" ;; esac
done
find_tool() { PATH=$sbin_path command -v "$1" 2>/dev/null; }

# ---------------------------------------------------------------------------
# Host path: use the real kernel when it can do vcan.
host_vcan_ready() {
    [ "${UML_FORCE:-0}" = 1 ] && return 1
    local ip; ip=$(find_tool ip) || return 1
    if ! "$ip" link show dev vcan0 >/dev/null 2>&1; then
        # Creating an interface needs root; left in place afterwards so
        # concurrent runs never delete it under each other's feet.
        [ "$(id -u)" = 0 ] || return 1
        local mp; mp=$(find_tool modprobe) && "$mp" -q vcan 2>/dev/null && "$mp" -q can-j1939 2>/dev/null
        "$ip" link add dev vcan0 type vcan 2>/dev/null ||
            "$ip" link show dev vcan0 >/dev/null 2>&1 || return 1  # lost a race?
    fi
    "$ip" -o link show dev vcan0 2>/dev/null | grep -q '[<,]UP[,>]' && return 0
    "$ip" link set dev vcan0 up 2>/dev/null
}

if host_vcan_ready; then
    export UML_RUN_MODE=host
    start=$SECONDS
    # Background + wait, so bash's "Killed" notice can be silenced; stdin is
    # /dev/null, as in the UML guest. Forward INT/TERM to the command.
    timeout -k 5 "$timeout_s" "$@" </dev/null &
    cmd_pid=$!
    trap 'kill -TERM "$cmd_pid" 2>/dev/null' INT TERM HUP
    while :; do
        { wait "$cmd_pid"; rc=$?; } 2>/dev/null
        kill -0 "$cmd_pid" 2>/dev/null || break  # wait was cut short by a trap
    done
    # -k escalates to SIGKILL (status 137) if COMMAND ignores SIGTERM.
    if [ "$rc" = 137 ] && [ $((SECONDS - start)) -ge "$timeout_s" ]; then rc=124; fi
    [ "$rc" = 124 ] && echo "$prog: timeout after ${timeout_s}s" >&2
    exit "$rc"
fi

# ---------------------------------------------------------------------------
# UML path: check prerequisites first, never skip silently.
kernel=$(command -v "${UML_KERNEL:-linux.uml}" 2>/dev/null) ||
    die 2 "host kernel has no vcan support and ${UML_KERNEL:-linux.uml} was not found; install the Debian packages: $PKGS"
ip_bin=$(find_tool ip) || die 2 "'ip' not found; install the Debian packages: $PKGS"
insmod_bin=$(find_tool insmod) || die 2 "'insmod' not found; install the Debian packages: $PKGS"
bash_bin=$(command -v bash) || die 2 "bash not found"

uml_ver=$("$kernel" --version 2>/dev/null | head -n1)
moddir=${UML_MODULES:-/usr/lib/uml/modules/$uml_ver}
[ -d "$moddir" ] || die 2 "UML module tree '$moddir' missing; install the Debian packages: $PKGS"

# Load order matters: can-raw and can-j1939 (the kernel's J1939 stack, for
# j1939acd as a test peer) need can, vcan needs can-dev.
mods=()
for m in can can-raw can-j1939 can-dev vcan; do
    f=$(find "$moddir" \( -name "$m.ko" -o -name "$m.ko.*" \) -print -quit 2>/dev/null)
    [ -n "$f" ] || die 2 "UML module $m.ko not found under $moddir; install the Debian packages: $PKGS"
    mods+=("$f")
done

# Names in UML_PASS_ENV end up in generated shell code: validate them.
pass_vars=(PATH BUILD)
for v in ${UML_PASS_ENV:-}; do
    case $v in [A-Za-z_]*) ;; *) die 2 "bad variable name '$v' in UML_PASS_ENV" ;; esac
    case $v in *[!A-Za-z0-9_]*) die 2 "bad variable name '$v' in UML_PASS_ENV" ;; esac
    pass_vars+=("$v")
done

mem=${UML_MEM:-256M}
case $mem in
    *[0-9]M) mem_kb=$(( ${mem%M} * 1024 )) ;;
    *[0-9]G) mem_kb=$(( ${mem%G} * 1024 * 1024 )) ;;
    *) die 2 "UML_MEM must look like 256M or 1G, got '$mem'" ;;
esac

# Unique per run, so concurrent runs never collide. The path goes on the UML
# kernel command line, which splits on whitespace: fall back to /tmp then.
base=${TMPDIR:-/tmp}
case $base in *[[:space:]]*) base=/tmp ;; esac
work=$(mktemp -d "$base/uml-run.XXXXXXXX") || die 2 "cannot create temp dir under $base"

uml_pid= wd_pid= tail_pids=()
cleanup() {
    [ -n "$uml_pid" ] && kill -KILL -- -"$uml_pid" 2>/dev/null
    [ -n "$wd_pid" ] && kill -TERM "$wd_pid" 2>/dev/null
    [ ${#tail_pids[@]} -gt 0 ] && kill "${tail_pids[@]}" 2>/dev/null
    if [ "${UML_KEEP:-0}" = 1 ]; then echo "$prog: kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

# UML backs its RAM with a (deleted) file in $TMPDIR, else /dev/shm, else
# /tmp. It must be writable, exec-mountable and big enough (Docker's 64 MB
# /dev/shm would SIGBUS a 256M guest), so pick a suitable dir explicitly.
uml_tmp=
for d in /dev/shm "${TMPDIR:-}" /tmp "$work"; do
    [ -n "$d" ] && [ -d "$d" ] && [ -w "$d" ] || continue
    if command -v findmnt >/dev/null 2>&1; then
        findmnt -no OPTIONS --target "$d" 2>/dev/null | grep -qw noexec && continue
    fi
    avail=$(df -Pk "$d" 2>/dev/null | awk 'NR==2 {print $4}')
    [ -n "$avail" ] && [ "$avail" -lt "$mem_kb" ] && continue
    uml_tmp=$d; break
done
[ -n "$uml_tmp" ] || die 2 "no writable, exec-capable dir with $mem free for the UML memory file"

# Generated init (PID 1 inside UML). Values are %q-quoted for bash. The
# init keeps its own sane PATH; the caller's environment is applied only to
# COMMAND's subshell.
poweroff_bin=$(find_tool poweroff) || poweroff_bin=poweroff
q() { printf %q "$1"; }
{
    echo "#!$bash_bin"
    echo "# generated by $prog; runs as PID 1 inside User-Mode Linux"
    echo "export PATH=$(q "$sbin_path")"
    echo "W=$(q "$work")"
    # PID 1 must never just exit (kernel panic); always power off.
    echo "trap 'sync; $(q "$poweroff_bin") -f >/dev/null 2>&1 || echo o >/proc/sysrq-trigger' EXIT"
    echo 'mount -t proc proc /proc && mount -t sysfs sysfs /sys || exit 1'
    # Guest /dev is a fresh devtmpfs: give it a tmpfs /dev/shm like a host.
    echo 'mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm'
    for f in "${mods[@]}"; do
        echo "$(q "$insmod_bin") $(q "$f") || exit 1"
    done
    echo "$(q "$ip_bin") link add dev vcan0 type vcan || exit 1"
    echo "$(q "$ip_bin") link set dev vcan0 up || exit 1"
    echo 'echo "uml-run: vcan0 ready"'
    echo "dir=$(q "$PWD")"
    echo 'cd -- "$dir" || { echo "uml-run: cannot cd to $dir"; exit 1; }'
    echo '('
    echo '    unset PATH'
    for v in "${pass_vars[@]}"; do
        if [ -n "${!v+set}" ]; then echo "    export $v=$(q "${!v}")"; fi
    done
    echo '    export UML_RUN_MODE=uml'
    echo "    umask $(umask)"
    printf '    exec'; printf ' %q' "$@"; echo
    echo ') </dev/null >"$W/stdout" 2>"$W/stderr"'
    # Written via rename so the host never reads a half-written status.
    echo 'echo $? >"$W/status.tmp" && mv "$W/status.tmp" "$W/status"'
} >"$work/init"
chmod +x "$work/init"
: >"$work/stdout"
: >"$work/stderr"

# Own session/process group (setsid) so a timeout can kill every host
# process UML spawned. stdin/stdout are not a tty: UML console noise goes to
# console.log and the caller's terminal is never put into raw mode.
TMPDIR=$uml_tmp setsid "$kernel" \
    mem="$mem" root=/dev/root rootfstype=hostfs rootflags=/ rw \
    init="$work/init" con=null con0=fd:0,fd:1 \
    umid="uml-run-$$-${work##*.}" uml_dir="$work/uml" \
    </dev/null >"$work/console.log" 2>&1 &
uml_pid=$!

# Stream COMMAND's output live; hostfs writes reach the host file at once.
# tail --pid does a final read after UML exits, so nothing is lost.
tail -q -s 0.2 --pid="$uml_pid" -n +1 -f "$work/stdout" &
tail_pids+=($!)
tail -q -s 0.2 --pid="$uml_pid" -n +1 -f "$work/stderr" >&2 &
tail_pids+=($!)

# Watchdog: background sleep + wait so that TERM stops it promptly and no
# stray sleep keeps the caller's stdout pipe open.
(
    trap 'kill $s 2>/dev/null; exit 0' TERM
    sleep "$timeout_s" & s=$!
    wait "$s"
    : >"$work/timed-out"
    kill -KILL -- -"$uml_pid" 2>/dev/null
) </dev/null >/dev/null 2>&1 &
wd_pid=$!

# (stderr hidden: bash would print a "Killed" job notice on timeout)
{ wait "$uml_pid"; uml_rc=$?; } 2>/dev/null
kill -KILL -- -"$uml_pid" 2>/dev/null  # stragglers of the group, if any
uml_pid=
kill -TERM "$wd_pid" 2>/dev/null; wait "$wd_pid" 2>/dev/null; wd_pid=
wait "${tail_pids[@]}" 2>/dev/null; tail_pids=()

show_console() {
    echo "$prog: --- last lines of UML console log ---" >&2
    tail -n 25 "$work/console.log" >&2
    echo "$prog: --- end of UML console log ---" >&2
}

if [ -e "$work/timed-out" ]; then
    echo "$prog: timeout after ${timeout_s}s, UML killed" >&2
    show_console
    exit 124
fi
if [ ! -s "$work/status" ]; then
    echo "$prog: UML exited (status $uml_rc) without recording COMMAND's exit status" >&2
    show_console
    exit 125
fi
rc=$(cat "$work/status")
case $rc in ''|*[!0-9]*) echo "$prog: garbled status '$rc'" >&2; show_console; exit 125 ;; esac
exit "$rc"

# SPDX-License-Identifier: MIT
# Sourced by run_target.sh and run_m0.sh: one link's golden-scenario frames
# on a target against the host's.
# golden_same TAG HOST_OUTPUT TARGET_OUTPUT TARGET_EXIT_STATUS WHERE: one
# result line (the caller's result function): the TAG lines of both
# outputs identical (frames and summary), more than 400 frames, the target
# exited with 0.
golden_same() {
    local tag=$1 host=$2 target=$3 st=$4 where=$5 n d
    n=$(grep -c "^$tag [0-9]" "$host")
    diff <(grep "^$tag" "$host") <(grep "^$tag" "$target") >"$target.diff" # the frames and the summary line
    d=$?
    [ "$st" -eq 0 ] && [ "$d" -eq 0 ] && [ "$n" -gt 400 ]
    result "golden scenario, $tag link: $n transmitted frames identical on $where and the host" $?
    [ "$d" -eq 0 ] || head -5 "$target.diff"
}

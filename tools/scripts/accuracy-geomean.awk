# SPDX-License-Identifier: MIT
# The geometric mean over the scenarios of one link's RMS error against
# another's, each output, from tools/scripts/accuracy.sh's CSV:
#
#   awk -F, -v c=CONTACT -v l=LINK -v b=REF -v run=model|node [-v fmt=%.4f] -f accuracy-geomean.awk FILE
#
# prints "pull fz torque" (fmt, default %.4f), or "nan nan nan" when no
# scenario has both links. RMS values are floored at 0.01, the CSV's
# resolution, so that a zero does not end the product.
function fl(x) { return x < 0.01 ? 0.01 : x }
NR > 1 && $2 == c && $4 == run && ($3 == l || $3 == b) {
    for (o = 1; o <= 3; o++) v[$1, $3, o] = $(4 + o)
    s[$1] = 1
}
END {
    if (fmt == "") fmt = "%.4f"
    for (k in s) {
        if (!((k, l, 1) in v) || !((k, b, 1) in v)) continue
        n++
        for (o = 1; o <= 3; o++) g[o] += log(fl(v[k, l, o]) / fl(v[k, b, o]))
    }
    if (n == 0) { print "nan nan nan"; exit }
    printf fmt " " fmt " " fmt "\n", exp(g[1] / n), exp(g[2] / n), exp(g[3] / n)
}

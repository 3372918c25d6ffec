# SPDX-License-Identifier: MIT
# The trainer's part of make bench, sourced by tools/bench/bench.sh (its say, step,
# field, ratio, $work, $GEN, $TRAIN, $BUILD): the spring-damper map against
# scikit-learn peers on fresh generator seeds, the error against the
# support-vector budget, the optimizers at equal budgets, shared against
# per-output kernels, exact against naive CV, training time, the envelope
# flag on bus-like scenarios, and the figures of docs/training.md.
#
# Peers: tools/bench/bench-peer.py on Debian's python3-sklearn (a benchmark only).
PY=/usr/bin/python3
"$PY" -c 'import sklearn' 2>/dev/null || { echo "bench: tools/bench/bench-peer.py needs scikit-learn: install the Debian package python3-sklearn" >&2; exit 1; }
peer() { "$PY" tools/bench/bench-peer.py "$@"; }
# Generator seeds never used while the trainer was developed (gen/ uses 1).
SEEDS="31 32 33"
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
# test_Fx / test_Fz / test_M NRMSE of a tire-train report, as percentages
nrmse3() { awk '/^test_(Fx|Fz|M) / { printf "%s%.2f", sep, 100 * $4; sep = " / " }' "$1"; }
peer3() { awk '/^nrmse_/ { printf "%s%.2f", sep, 100 * $2; sep = " / " }' "$1"; }
bound3() { awk '/^fixed_bound/ { print $2 " / " $4 " / " $6 }' "$1"; }

step "training data"
for s in $SEEDS; do
    "$GEN" --samples 3000 --test-samples 1000 --seed "$s" --out "$work/d$s.csv" --test-out "$work/t$s.csv" 2>/dev/null
done
"$GEN" --samples 20000 --test-samples 0 --seed 3 --out "$work/d20000.csv" 2>/dev/null
head -1001 "$work/d31.csv" >"$work/d1000.csv"
head -401 "$work/d31.csv" >"$work/d400.csv"

# --------------------------------------------------------------- peers ---
step "tire-train against scikit-learn peers"
say "## The spring-damper map against scikit-learn peers (held-out manoeuvres, 3 fresh seeds)"
say ""
say "Each seed: \`tire-datagen --samples 3000 --test-samples 1000 --seed S\`; held-out rows from"
say "manoeuvres the training never saw. tire-train with no option but \`--max-sv M\` (its defaults),"
say "evaluated through the core's float map (tire_lssvm_eval: clamp, blend and fallback included)."
say "Peers (tools/bench/bench-peer.py, scikit-learn $("$PY" -c 'import sklearn; print(sklearn.__version__)')): the same"
say "z-scored data, an RBF kernel tuned by a 10 x 10 grid over gamma and the ridge penalty with 5-fold"
say "CV (GridSearchCV, 2 jobs): Nystroem(M) + Ridge, and the dense KernelRidge (every training row a"
say "support vector) on the seeds where tire-train is above 3 % on an output. Two more peers at 64:"
say "pipeline:64, the map's own input tricks on a generic pipeline (asinh(z) on every z-scored input whose"
say "training rows reach beyond 6 sd, tire-train's warp rule; Nystroem(64) features of those inputs"
say "beside the inputs themselves as linear features, one Ridge; the same grid), and MLP 32-32"
say "(MLPRegressor, two tanh layers of 32, Adam, early stopping on 10 % of the rows, run until 100"
say "epochs bring no gain of 1e-8 in their R^2; a 5-fold grid over its L2 penalty 1e-6, 1e-4, 1e-2)."
say "Wall: tire-train's whole process; the peers' fit and predict without Python's start-up and imports"
say "(in their favour)."
say "CV MSE: mean 5-fold validation MSE of the z-scored outputs (different fold splits: compare roughly)."
say ""
say "| seed | model | wall s | CV MSE | held-out NRMSE % F_Ax / F_Az / M_A | stated fixed-point bound N / N / N m |"
say "|---|---|---|---|---|---|"
: >"$work/verdict.txt"
: >"$work/losses.txt"
for s in $SEEDS; do
    for m in 64 32; do
        t0=$(now)
        "$TRAIN" --data "$work/d$s.csv" --test "$work/t$s.csv" --max-sv "$m" --quiet 2>/dev/null >"$work/ours$m-$s.txt"
        echo "$s $m $(since "$t0")" >"$work/ours$m-$s.time"
        peer --train "$work/d$s.csv" --test "$work/t$s.csv" --model "nystroem:$m" >"$work/nys$m-$s.txt"
    done
    peer --train "$work/d$s.csv" --test "$work/t$s.csv" --model pipeline:64 >"$work/pipe64-$s.txt"
    peer --train "$work/d$s.csv" --test "$work/t$s.csv" --model mlp:32-32 >"$work/mlp-$s.txt"
    krr=""
    if awk '/^test_(Fx|Fz|M) / { if ($4 > 0.03) above = 1 } END { exit !above }' "$work/ours64-$s.txt"; then
        peer --train "$work/d$s.csv" --test "$work/t$s.csv" --model krr >"$work/krr-$s.txt"
        krr="$work/krr-$s.txt"
    fi
    for m in 64 32; do
        say "| $s | tire-train --max-sv $m | $(awk '{ print $3 }' "$work/ours$m-$s.time") | $(field cv_mse "$work/ours$m-$s.txt") | $(nrmse3 "$work/ours$m-$s.txt") | $(bound3 "$work/ours$m-$s.txt") |"
        say "| $s | Nystroem($m) + Ridge | $(field fit_seconds "$work/nys$m-$s.txt") | $(field cv_mse "$work/nys$m-$s.txt") | $(peer3 "$work/nys$m-$s.txt") | - |"
        if [ "$m" = 64 ]; then
            say "| $s | pipeline:64 (asinh on $(field warped "$work/pipe64-$s.txt"), Nystroem(64) + linear, Ridge) | $(field fit_seconds "$work/pipe64-$s.txt") | $(field cv_mse "$work/pipe64-$s.txt") | $(peer3 "$work/pipe64-$s.txt") | - |"
            say "| $s | MLP 32-32 tanh, early stopping ($(field iterations "$work/mlp-$s.txt") epochs) | $(field fit_seconds "$work/mlp-$s.txt") | $(field cv_mse "$work/mlp-$s.txt") | $(peer3 "$work/mlp-$s.txt") | - |"
        fi
    done
    if [ -n "$krr" ]; then
        say "| $s | KernelRidge, dense (3000 SV) | $(field fit_seconds "$krr") | $(field cv_mse "$krr") | $(peer3 "$krr") | - |"
    fi
    # per output: lower than pipeline:64, MLP 32-32, Nystroem at 64 and 32; at 64 <= 3 %,
    # or no worse than the dense peer. Verdict rows to verdict.txt, the outputs
    # where the map is not lower than a peer (a loss or a tie) to losses.txt.
    awk -v s="$s" -v krr="$krr" -v losses="$work/losses.txt" '
        FNR == 1 { f++ }
        f == 1 && /^test_(Fx|Fz|M) / { o64[++a] = $4 }
        f == 2 && /^test_(Fx|Fz|M) / { o32[++b] = $4 }
        f == 3 && /^nrmse_/ { n64[++c] = $2 }
        f == 4 && /^nrmse_/ { n32[++d] = $2 }
        f == 5 && /^nrmse_/ { p64[++g] = $2 }
        f == 6 && /^nrmse_/ { mlp[++h] = $2 }
        f == 7 && /^nrmse_/ { k[++e] = $2 }
        # tire-train reports its NRMSE to 4 decimals: closer than half of that is a tie
        function vs(ours, peer, label) {
            if (ours < peer - 0.00005) return "yes"
            tie = (ours <= peer + 0.00005) ? "tie" : "no"
            printf("seed %s %s: %s %.2f %% against the map %.2f %%%s\n", s, name[i], label, 100 * peer, 100 * ours, (tie == "tie") ? " (a tie at the report'"'"'s 4 decimals)" : "") >>losses
            return sprintf("%s (%.2f %% against %.2f %%)", tie, 100 * ours, 100 * peer)
        }
        END {
            split("F_Ax F_Az M_A", name, " ")
            for (i = 1; i <= 3; i++) {
                t = (o64[i] <= 0.03) ? "<= 3 %" : ((krr != "" && o64[i] <= k[i]) ? "above 3 %, <= dense KernelRidge " sprintf("%.2f %%", 100 * k[i]) : "no: above 3 %" (krr != "" ? ", above dense KernelRidge " sprintf("%.2f %%", 100 * k[i]) : ""))
                vp = vs(o64[i], p64[i], "pipeline:64")
                vm = vs(o64[i], mlp[i], "MLP 32-32")
                vn = vs(o64[i], n64[i], "Nystroem(64)")
                v32 = vs(o32[i], n32[i], "Nystroem(32) (map at 32 SV)")
                printf "| %s | %s | %s | %s | %s | %s | %s |\n", s, name[i], vp, vm, vn, v32, t
            }
        }' "$work/ours64-$s.txt" "$work/ours32-$s.txt" "$work/nys64-$s.txt" "$work/nys32-$s.txt" \
        "$work/pipe64-$s.txt" "$work/mlp-$s.txt" ${krr:+"$krr"} >>"$work/verdict.txt"
done
say ""
say "| seed | output | lower than pipeline:64? | lower than MLP 32-32? | lower than Nystroem(64)? | lower than Nystroem(32) at 32 SV? | 64 SV: within 3 %? |"
say "|---|---|---|---|---|---|---|"
while read -r line; do say "$line"; done <"$work/verdict.txt"
say ""
# column c of the verdict table: how many of the 9 seed-outputs say yes (or <= ...)
beats() { awk -F'|' -v c="$1" '$(c + 1) ~ /^ (yes|<=|above 3 %, <=)/ { n++ } END { print n + 0 }' "$work/verdict.txt"; }
n_pipe=$(beats 3)
n_mlp=$(beats 4)
n_nys=$(beats 5)
n_3=$(beats 7)
say "\`\`\`"
say "bench: map beats pipeline:64 on $n_pipe of 9 seed-outputs"
say "bench: map beats mlp:32-32 on $n_mlp of 9 seed-outputs"
say "bench: map beats nystroem:64 on $n_nys of 9 seed-outputs"
say "bench: map within 3 % (or <= dense KernelRidge) on $n_3 of 9 seed-outputs"
say "\`\`\`"
say ""
for p in "pipeline:64 $n_pipe" "mlp:32-32 $n_mlp" "nystroem:64 $n_nys"; do
    set -- $p
    step "map beats $1 on $2 of 9 seed-outputs"
done
if [ -s "$work/losses.txt" ]; then
    say "Where the map loses or ties (held-out NRMSE of the peer against the map's, 64 SV unless named):"
    say ""
    while read -r line; do say "- $line"; done <"$work/losses.txt"
else
    say "The map is lower than every peer on every output of every seed."
fi
say ""
for s in $SEEDS; do
    say "Seed $s: tire-train --max-sv 64 took $(awk '{ print $3 }' "$work/ours64-$s.time") s, Nystroem(64) + Ridge $(field fit_seconds "$work/nys64-$s.txt") s (ratio $(ratio "$(awk '{ print $3 }' "$work/ours64-$s.time")" "$(field fit_seconds "$work/nys64-$s.txt")")), pipeline:64 $(field fit_seconds "$work/pipe64-$s.txt") s, MLP 32-32 $(field fit_seconds "$work/mlp-$s.txt") s."
done
say ""

# ------------------------------------------------- error against M ---
step "error against the support-vector budget"
say "## Error and cost against the support-vector budget M (seed 31, the default search)"
say ""
say "| M | CV MSE | held-out NRMSE % F_Ax / F_Az / M_A | stated fixed-point bound | max \|alpha\| / max \|y\| | float eval + Jacobian, ns (host) |"
say "|---|---|---|---|---|---|"
for m in 16 32 64 128; do
    mkdir -p "$work/m$m"
    "$TRAIN" --data "$work/d31.csv" --test "$work/t31.csv" --max-sv "$m" --quiet --emit "$work/m$m" 2>/dev/null >"$work/m.txt"
    # the cost of this M: the same bench, linked against this model
    ${CC:-cc} -O2 -std=c99 -Icore -I"$work/m$m" -Itools/lib -Itools/bench tools/bench/bench-core.c tools/bench/bench-lssvm-ref.c tools/lib/cli.c core/*/*.c "$work/m$m/tire_lssvm_model.c" -lm -o "$work/bench-m$m"
    ns=$("$work/bench-m$m" time | awk -F, '$1 == "eval" { print $3 }')
    say "| $m | $(field cv_mse "$work/m.txt") | $(nrmse3 "$work/m.txt") | $(bound3 "$work/m.txt") | $(awk '/^alpha_ratio/ { print $2 " / " $3 " / " $4 }' "$work/m.txt") | $ns |"
done
say ""

# ------------------------------------------------------ optimizers ---
step "optimizers at equal budgets"
say "## HPSO, PSO, random search and the coordinate grid at equal budgets (10 seeds)"
say ""
say "Seed k = 1..10: \`tire-datagen --samples 1000 --test-samples 0 --seed 40+k\` and \`tire-train --max-sv 32"
say "--refine 0 --seed k --optimizer O --budget B\` (the seed also sets the fold split and the prototypes);"
say "the fitness of all four is the same deterministic function of the 7 length scales (gamma tuned per"
say "output inside it, the bound limit applied). CV MSE of the best point found; wins: the seeds on which"
say "the optimizer found the lowest CV MSE of the four (a tie counts for each)."
say ""
say "| budget | optimizer | mean CV MSE | std | best | worst | wins of 10 |"
say "|---|---|---|---|---|---|---|"
for k in 1 2 3 4 5 6 7 8 9 10; do
    "$GEN" --samples 1000 --test-samples 0 --seed $((40 + k)) --out "$work/o$k.csv" 2>/dev/null
done
for b in 100 1000 10000; do
    : >"$work/opt-$b.txt"
    for k in 1 2 3 4 5 6 7 8 9 10; do
        for o in hpso pso random grid; do
            "$TRAIN" --data "$work/o$k.csv" --max-sv 32 --refine 0 --seed "$k" --optimizer "$o" --budget "$b" --quiet \
                2>/dev/null >"$work/o.txt"
            echo "$k $o $(field cv_mse "$work/o.txt")" >>"$work/opt-$b.txt"
        done
    done
    awk -v b="$b" '
        { v[$1, $2] = $3; if (!(($1) in best) || $3 < best[$1]) best[$1] = $3; seeds[$1] = 1 }
        END {
            split("hpso pso random grid", names, " ")
            for (i = 1; i <= 4; i++) {
                o = names[i]; n = 0; s = 0; q = 0; w = 0; lo = 1e30; hi = -1
                for (k in seeds) { x = v[k, o]; n++; s += x; q += x * x; lo = (x < lo) ? x : lo; hi = (x > hi) ? x : hi; if (x <= best[k]) w++ }
                m = s / n
                printf "| %s | %s | %.4e | %.1e | %.4e | %.4e | %d |\n", b, o, m, sqrt((q / n - m * m > 0) ? q / n - m * m : 0), lo, hi, w
            }
        }' "$work/opt-$b.txt" >"$work/opt-$b.md"
    while read -r line; do say "$line"; done <"$work/opt-$b.md"
done
say ""

# ----------------------------------------------- per-output kernels ---
step "shared against per-output kernels"
say "## One kernel for the three outputs, or one per output (seed 31)"
say ""
say "Per output: the search and the fit weigh only that output (\`--output-weights\`), 21 support vectors"
say "each, so that three kernel sums cost what one of 63 does in the core's loop (its cost is per support"
say "vector; it always evaluates all three outputs). Shared: the default model with 64."
say ""
say "| kernels | support vectors | held-out NRMSE % F_Ax / F_Az / M_A |"
say "|---|---|---|"
say "| one, shared (default) | 64 | $(nrmse3 "$work/ours64-31.txt") |"
per=""
for w in "1,0,0 Fx" "0,1,0 Fz" "0,0,1 M"; do
    set -- $w
    "$TRAIN" --data "$work/d31.csv" --test "$work/t31.csv" --max-sv 21 --output-weights "$1" --quiet 2>/dev/null >"$work/per.txt"
    per="$per${per:+ / }$(awk -v o="$2" '$1 == "test_" o { printf "%.2f", 100 * $4 }' "$work/per.txt")"
done
say "| one per output | 3 x 21 | $per |"
say ""

# ------------------------------------------------- exact vs naive CV ---
# Seconds per fitness evaluation (a 16-point coordinate grid, search time only).
per_eval() { # data, extra options...
    local data=$1
    shift
    "$TRAIN" --data "$data" --optimizer grid --budget 16 --refine 0 --quiet --threads 1 "$@" 2>/dev/null >"$work/one.txt"
    awk '$1 == "search_seconds" { s = $2 } $1 == "evaluations" { n = $2 } END { printf "%.4f", s / n }' "$work/one.txt"
}
step "exact vs naive CV"
say "## Exact CV against naive retraining: seconds per fitness evaluation (16 evaluations), one thread"
say ""
say "Fixed-size with exact K-fold CV: one evaluation includes the per-output tuning of gamma (about 20"
say "values on one set of factorised Grams); naive and leave-one-out: gamma is a search dimension."
say "Corners: \`--check-cv-corners\`, the largest relative difference of the CV MSE between the exact path"
say "and retraining per fold over the 256 corners of the default box (each length scale at 0.1 or 100,"
say "gamma at 0.1 or 1e7)."
say ""
say "| model | rows | CV | exact s | naive s | naive / exact | largest relative difference at the 256 corners |"
say "|---|---|---|---|---|---|---|"
cv_row() { # label, data, rows, cv, corners (yes/no), extra...
    local label=$1 data=$2 rows=$3 cv=$4 corners=$5
    shift 5
    local te tn diff="not run (LOO: n retrainings per corner)"
    te=$(per_eval "$data" --cv "$cv" "$@")
    tn=$(per_eval "$data" --cv "$cv" --naive-cv "$@")
    if [ "$corners" = yes ]; then
        "$TRAIN" --data "$data" --fixed 100,1 --cv "$cv" --check-cv-corners --quiet "$@" 2>/dev/null >"$work/one.txt"
        diff=$(awk '$1 == "cv_corners" { print $10 }' "$work/one.txt")
    fi
    say "| $label | $rows | $cv | $te | $tn | $(ratio "$tn" "$te") | $diff |"
}
cv_row dense "$work/d1000.csv" 1000 kfold:5 yes
cv_row dense "$work/d1000.csv" 1000 kfold:10 no
cv_row dense "$work/d400.csv" 400 loo no
cv_row "fixed-size, 64 SV" "$work/d31.csv" 3000 kfold:5 yes --max-sv 64
cv_row "fixed-size, 64 SV" "$work/d31.csv" 3000 kfold:10 yes --max-sv 64
cv_row "fixed-size, 64 SV" "$work/d400.csv" 400 loo no --max-sv 64
say ""

# ---------------------------------------------------- training time ---
step "training time"
train_time() { # data, threads, extra...
    local data=$1 threads=$2
    shift 2
    local t0
    t0=$(now)
    "$TRAIN" --data "$data" --threads "$threads" --quiet "$@" 2>/dev/null >"$work/tt.txt"
    since "$t0"
}
say "## Training time (64 support vectors, 5-fold exact CV, default search)"
say ""
say "| rows | evaluations | threads | whole run s | search s |"
say "|---|---|---|---|---|"
t=$(train_time "$work/d31.csv" "$(nproc)" --max-sv 64)
say "| 3000 | $(field evaluations "$work/tt.txt") | $(nproc) | $t | $(field search_seconds "$work/tt.txt") |"
t1=$(train_time "$work/d20000.csv" 1 --max-sv 64 --budget 100 --refine 0)
s1=$(field search_seconds "$work/tt.txt")
say "| 20000 | $(field evaluations "$work/tt.txt") | 1 | $t1 | $s1 |"
t2=$(train_time "$work/d20000.csv" "$(nproc)" --max-sv 64 --budget 100 --refine 0)
s2=$(field search_seconds "$work/tt.txt")
say "| 20000 | $(field evaluations "$work/tt.txt") | $(nproc) | $t2 | $s2 |"
say ""
say "Thread scaling of the search at 20000 rows: $(ratio "$s1" "$s2") x with $(nproc) threads (same result bytes)."
say ""

# ------------------------------------------------ envelope on the bus ---
step "envelope flag on bus-like scenarios"
say "## The LSSVM link on bus-like inputs: LINK_ENVELOPE (status bit 9)"
say ""
say "\`build/f64/tire-sim run --model lssvm --tick-ms 0.1 --scenario S\` with the committed model (gen/):"
say "the share of the rows (4 wheels, every 0.1 ms tick) whose status has bit 9, the map's input outside"
say "its training box or away from its support vectors."
say ""
say "| scenario | rows | flagged |"
say "|---|---|---|"
for s in load_osc_6hz load_osc_15hz load_ramps slip_changes torque_ripple_30hz field_pass; do
    "$BUILD/f64/tire-sim" run --model lssvm --tick-ms 0.1 --scenario "tools/scenarios/$s.csv" 2>/dev/null >"$work/env.csv"
    say "$(awk -F, -v s="$s" 'NR > 1 { n++; if (int($10 / 512) % 2) f++ } END { printf "| %s | %d | %.2f %% |", s, n, 100 * f / n }' "$work/env.csv")"
done
say ""

# ---------------------------------------------------------- figures ---
step "training figures"
mkdir -p "$work/fig-default" "$work/fig-compare" docs/figures
"$TRAIN" --data "$work/d31.csv" --test "$work/t31.csv" --max-sv 64 --quiet --plot "$work/fig-default" 2>/dev/null >/dev/null
"$TRAIN" --data "$work/d31.csv" --max-sv 64 --refine 0 --budget 1000 --optimizer hpso,pso,random,grid --quiet \
    --plot "$work/fig-compare" 2>/dev/null >/dev/null
cp "$work/fig-compare/convergence.png" docs/figures/training_convergence.png
cp "$work/fig-default/predicted_vs_true.png" docs/figures/training_predicted.png
cp "$work/fig-default/residuals.png" docs/figures/training_residuals.png
say "Figures of docs/training.md (seed 31): docs/figures/training_convergence.png (the four optimizers,"
say "1000 evaluations each), training_predicted.png and training_residuals.png (the default 64-SV model)."
say ""

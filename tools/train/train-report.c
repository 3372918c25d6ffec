/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L

#include "train-report.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "outfile.h"
#include "linalg.h"

static const char *const output_names[LSSVM_OUT] = {"Fx", "Fz", "M"};
static const char *const figures[] = {"convergence.png", "predicted_vs_true.png", "residuals.png"};
#define FIGURE_COUNT (sizeof figures / sizeof figures[0])

static const char *gnuplot_program(void)
{
    const char *g = getenv("GNUPLOT");
    return (g != NULL && g[0] != '\0') ? g : "gnuplot";
}

const char *report_figure(size_t i)
{
    return (i < FIGURE_COUNT) ? figures[i] : NULL;
}

bool report_outputs_writable(const train_options_t *opt)
{
    if (opt->json != NULL && !outfile_check("tire-train", opt->json, "--json checked before the search")) {
        return false;
    }
    if (opt->plot == NULL) {
        return true;
    }
    for (size_t i = 0; i < FIGURE_COUNT; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", opt->plot, figures[i]);
        if (!outfile_check("tire-train", path, "--plot checked before the search")) {
            return false;
        }
    }
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s --version >/dev/null 2>&1", gnuplot_program());
    if (system(cmd) != 0) {
        fprintf(stderr, "tire-train: --plot needs gnuplot ('%s' does not run): install the Debian package gnuplot-nox\n",
                gnuplot_program());
        return false;
    }
    return true;
}

/* ------------------------------------------------------ accuracy --- */

/* Physical inputs to physical outputs. */
typedef void (*predict_fn)(const void *model, const double x[LSSVM_IN], double y[LSSVM_OUT]);

/* The map exactly as the firmware evaluates it: the core's float path on the
 * emitted tables (double build), envelope clamp and fallback blend included. */
static void predict_core(const void *model, const double x[LSSVM_IN], double y[LSSVM_OUT])
{
    uint32_t st = 0U;
    (void)tire_lssvm_eval(model, x, y, NULL, &st);
}

/* The core's envelope verdict on a row: outside the box or in the blend. */
static bool row_flagged(const tire_lssvm_t *core, const double *row)
{
    double y[LSSVM_OUT];
    uint32_t st = 0U;
    (void)tire_lssvm_eval(core, row, y, NULL, &st);
    return st != 0U;
}

/* Over the rows of test (all, or only those the core does not flag). */
static void accuracy(const dataset_t *test, const tire_lssvm_t *core, predict_fn predict, const void *model,
                     bool inside_only, accuracy_t *a)
{
    double sse[LSSVM_OUT] = {0, 0, 0};
    double mean[LSSVM_OUT] = {0, 0, 0};
    double sst[LSSVM_OUT] = {0, 0, 0};
    size_t used = 0;
    for (size_t i = 0; i < test->n; i++) {
        if (!inside_only || !row_flagged(core, &test->rows[i * DATASET_COLUMNS])) {
            used++;
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                mean[o] += test->rows[(i * DATASET_COLUMNS) + LSSVM_IN + o];
            }
        }
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        mean[o] /= (double)used;
    }
    for (size_t i = 0; i < test->n; i++) {
        const double *row = &test->rows[i * DATASET_COLUMNS];
        if (inside_only && row_flagged(core, row)) {
            continue;
        }
        double y[LSSVM_OUT];
        predict(model, row, y);
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            const double e = row[LSSVM_IN + o] - y[o];
            const double dm = row[LSSVM_IN + o] - mean[o];
            sse[o] += e * e;
            sst[o] += dm * dm;
        }
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        a->nrmse[o] = sqrt(sse[o] / sst[o]);
        a->r2[o] = 1.0 - (sse[o] / sst[o]);
    }
    a->rows = used;
}

/* Best affine map on the scaled data: least squares through the normal equations. */
typedef struct {
    double w[LSSVM_IN + 1][LSSVM_OUT];
    const scaling_t *scaling;
} linear_model_t;

static bool fit_linear(const lssvm_data_t *d, linear_model_t *lin)
{
    enum { P = LSSVM_IN + 1 };
    double a[P * P] = {0};
    double b[P * LSSVM_OUT] = {0};
    for (size_t i = 0; i < d->n; i++) {
        double z[P];
        memcpy(z, &d->x[i * LSSVM_IN], LSSVM_IN * sizeof z[0]);
        z[LSSVM_IN] = 1.0;
        for (size_t r = 0; r < P; r++) {
            for (size_t c = 0; c <= r; c++) {
                a[(r * P) + c] += z[r] * z[c];
            }
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                b[(r * LSSVM_OUT) + o] += z[r] * d->y[(i * LSSVM_OUT) + o];
            }
        }
    }
    if (la_cholesky(a, P, P) != 0) {
        return false;
    }
    la_solve_lower(a, P, P, b, LSSVM_OUT, LSSVM_OUT);
    la_solve_lower_t(a, P, P, b, LSSVM_OUT, LSSVM_OUT);
    memcpy(lin->w, b, sizeof lin->w);
    return true;
}

static void predict_linear(const void *model, const double x[LSSVM_IN], double y[LSSVM_OUT])
{
    const linear_model_t *lin = model;
    const scaling_t *s = lin->scaling;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        double v = lin->w[LSSVM_IN][o];
        for (size_t c = 0; c < LSSVM_IN; c++) {
            v += lin->w[c][o] * train_scaled_input(s, c, x[c]);
        }
        y[o] = s->mean[LSSVM_IN + o] + (s->sd[LSSVM_IN + o] * v);
    }
}

/* The rows the figures show: the test set, or the training rows without one. */
static const dataset_t *plotted(const report_t *rep)
{
    return (rep->test != NULL) ? rep->test : rep->train;
}

bool report_evaluate(report_t *rep)
{
    const dataset_t *set = plotted(rep);
    rep->pred = malloc(set->n * LSSVM_OUT * sizeof *rep->pred);
    if (rep->pred == NULL) {
        fprintf(stderr, "tire-train: out of memory for %zu predictions\n", set->n);
        return false;
    }
    for (size_t i = 0; i < set->n; i++) {
        predict_core(rep->core, &set->rows[i * DATASET_COLUMNS], &rep->pred[i * LSSVM_OUT]);
    }
    if (rep->test == NULL) {
        return true;
    }
    linear_model_t lin;
    lin.scaling = rep->scaling;
    if (!fit_linear(rep->data, &lin)) {
        fprintf(stderr, "tire-train: the linear reference fit failed\n");
        return false;
    }
    rep->test_flagged = 0;
    for (size_t i = 0; i < rep->test->n; i++) {
        rep->test_flagged += row_flagged(rep->core, &rep->test->rows[i * DATASET_COLUMNS]) ? 1U : 0U;
    }
    accuracy(rep->test, rep->core, predict_core, rep->core, false, &rep->lssvm_all);
    accuracy(rep->test, rep->core, predict_linear, &lin, false, &rep->linear_all);
    accuracy(rep->test, rep->core, predict_core, rep->core, true, &rep->lssvm_inside);
    accuracy(rep->test, rep->core, predict_linear, &lin, true, &rep->linear_inside);
    return true;
}

/* -------------------------------------------------------- stdout --- */

/* A coordinate of report_t's edges: sigma_i (i < 7) or the gamma of an output. */
static const char *edge_name(size_t d)
{
    static const char *const gamma_names[LSSVM_OUT] = {"gamma_Fx", "gamma_Fz", "gamma_M"};
    return (d < LSSVM_IN) ? dataset_column_names[d] : gamma_names[d - LSSVM_IN];
}

static const char *phase(const swarm_result_t *r, swarm_kind_t kind)
{
    return (kind == SWARM_HPSO) ? (r->merged ? ", merged" : ", two groups") : "";
}

void report_print(const train_options_t *opt, const report_t *rep, FILE *out)
{
    const swarm_result_t *r = &rep->result;
    const swarm_kind_t kind = opt->kinds[rep->best_kind];
    fprintf(out, "optimizer        %s\nevaluations      %zu (best after %zu)\niterations       %zu%s\n",
            opt->fixed ? "none" : swarm_kind_name(kind), r->evaluations, r->evaluations_to_best, r->iterations,
            opt->fixed ? "" : phase(r, kind));
    for (size_t k = 0; !opt->fixed && opt->kind_count > 1 && k < opt->kind_count; k++) {
        fprintf(out, "compared_%-7s cv_mse %.9e, best after %zu of %zu evaluations\n", swarm_kind_name(opt->kinds[k]),
                rep->kind_result[k].fitness, rep->kind_result[k].evaluations_to_best, rep->kind_result[k].evaluations);
    }
    if (rep->refine_trace != NULL) {
        fprintf(out, "refined          cv_mse %.9e after %zu evaluations with the prototypes re-placed: %s\n",
                rep->refine_result.fitness, rep->refine_len, rep->refined ? "used" : "not lower, not used");
    }
    fprintf(out, "cv_mse           %.9e (%s, %zu folds)\ngamma            %.9g %.9g %.9g (F_Ax, F_Az, M_A)\nsigma           ",
            r->fitness, opt->naive ? "naive" : "exact", rep->folds, rep->hyper.gamma[0], rep->hyper.gamma[1],
            rep->hyper.gamma[2]);
    for (size_t i = 0; i < LSSVM_IN; i++) {
        fprintf(out, " %s %.6g", dataset_column_names[i], rep->hyper.sigma[i]);
    }
    fprintf(out, " (z-units)\n");
    if (opt->max_sv > 0) {
        fprintf(out, "nu               %g\n", rep->hyper.nu);
    }
    for (size_t e = 0; e < rep->edge_count; e++) {
        fprintf(out, "on_edge          %s\n", edge_name(rep->edges[e]));
    }
    fprintf(out, "search_seconds   %.4f\n", rep->search_seconds);
    if (opt->check) {
        fprintf(out, "cv_check         %.9e (%s), relative difference %.3e\n",
                opt->naive ? rep->check_exact : rep->check_naive, opt->naive ? "exact" : "naive", rep->check_diff);
    }
    if (opt->check_corners) {
        fprintf(out, "cv_corners       %u corners, largest relative difference exact vs naive %.3e at gamma %.3g",
                1U << TRAIN_DIM, rep->corner_diff, pow(10.0, rep->corner_at[TRAIN_DIM_GAMMA]));
        fprintf(out, ", sigma");
        for (size_t i = 0; i < LSSVM_IN; i++) {
            fprintf(out, " %.3g", pow(10.0, rep->corner_at[i]));
        }
        fprintf(out, "\n");
    }
    if (rep->test != NULL) {
        fprintf(out, "test_rows        %zu from %s; %zu outside the envelope or away from the data\n", rep->test->n,
                opt->test, rep->test_flagged);
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            fprintf(out, "test_%-2s          lssvm nrmse %.4f r2 %.5f | linear nrmse %.4f r2 %.5f\n", output_names[o],
                    rep->lssvm_all.nrmse[o], rep->lssvm_all.r2[o], rep->linear_all.nrmse[o], rep->linear_all.r2[o]);
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            fprintf(out, "inside_%-2s        lssvm nrmse %.4f r2 %.5f | linear nrmse %.4f r2 %.5f\n", output_names[o],
                    rep->lssvm_inside.nrmse[o], rep->lssvm_inside.r2[o], rep->linear_inside.nrmse[o],
                    rep->linear_inside.r2[o]);
        }
    }
    const double *b = rep->tables->bound;
    const double *ar = rep->prov->alpha_ratio;
    fprintf(out, "fixed_bound      %.4g N, %.4g N, %.4g N m\nalpha_ratio      %.4g %.4g %.4g (max |alpha| / max |y|)\n", b[0],
            b[1], b[2], ar[0], ar[1], ar[2]);
    if (rep->probes > 0) {
        fprintf(out, "passivity        %.3f of Table 1 at most below zero (own stiffness and damping, %zu probe rows)\n",
                rep->passivity, rep->probes);
    }
    fprintf(out, "run_seconds      %.4f\n", rep->run_seconds);
}

/* ---------------------------------------------------------- JSON --- */

/* A number with the given significant digits; null when it is not finite (JSON has no inf or nan). */
static void json_number(FILE *f, const char *before, int digits, double v)
{
    if (isfinite(v)) {
        fprintf(f, "%s%.*g", before, digits, v);
    } else {
        fprintf(f, "%snull", before);
    }
}

static void json_array(FILE *f, const double *v, size_t n)
{
    fprintf(f, "[");
    for (size_t i = 0; i < n; i++) {
        json_number(f, i ? ", " : "", 9, v[i]);
    }
    fprintf(f, "]");
}

/* A string with the JSON escapes it can need (paths). */
static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s != '\0'; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            fprintf(f, "\\%c", c);
        } else if (c < 0x20) {
            fprintf(f, "\\u%04x", c);
        } else {
            fputc(c, f);
        }
    }
    fputc('"', f);
}

static void json_accuracy(FILE *f, const char *name, const accuracy_t *a, bool last)
{
    fprintf(f, "    \"%s\": {\"rows\": %zu, \"nrmse\": ", name, a->rows);
    json_array(f, a->nrmse, LSSVM_OUT);
    fprintf(f, ", \"r2\": ");
    json_array(f, a->r2, LSSVM_OUT);
    fprintf(f, "}%s\n", last ? "" : ",");
}

bool report_json(train_outputs_t *set, const train_options_t *opt, const report_t *rep)
{
    FILE *f = train_output(set, opt->json);
    if (f == NULL) {
        return false;
    }
    const swarm_result_t *r = &rep->result;
    fprintf(f, "{\n  \"trainer\": \"%s\",\n  \"settings\": ", TRAINER_VERSION);
    json_string(f, opt->command);
    fprintf(f, ",\n  \"data\": ");
    json_string(f, opt->data);
    fprintf(f, ",\n  \"rows\": %zu,\n  \"support_vectors\": %zu,\n  \"folds\": %zu,\n", rep->train->n,
            rep->tables->m, rep->folds);
    fprintf(f, "  \"optimizer\": \"%s\",\n  \"evaluations\": %zu,\n  \"evaluations_to_best\": %zu,\n",
            opt->fixed ? "none" : swarm_kind_name(opt->kinds[rep->best_kind]), r->evaluations, r->evaluations_to_best);
    json_number(f, "  \"cv_mse\": ", 17, r->fitness);
    fprintf(f, ",\n  \"gamma\": ");
    json_array(f, rep->hyper.gamma, LSSVM_OUT);
    json_number(f, ",\n  \"nu\": ", 9, rep->hyper.nu);
    fprintf(f, ",\n  \"sigma\": {");
    for (size_t i = 0; i < LSSVM_IN; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", dataset_column_names[i]);
        json_number(f, "", 9, rep->hyper.sigma[i]);
    }
    fprintf(f, "},\n  \"on_edge\": [");
    for (size_t e = 0; e < rep->edge_count; e++) {
        fprintf(f, "%s\"%s\"", e ? ", " : "", edge_name(rep->edges[e]));
    }
    fprintf(f, "],\n  \"compared\": [");
    for (size_t k = 0; !opt->fixed && k < opt->kind_count; k++) {
        fprintf(f, "%s{\"optimizer\": \"%s\", ", k ? ", " : "", swarm_kind_name(opt->kinds[k]));
        json_number(f, "\"cv_mse\": ", 17, rep->kind_result[k].fitness);
        fprintf(f, ", \"evaluations_to_best\": %zu}", rep->kind_result[k].evaluations_to_best);
    }
    fprintf(f, "],\n  \"search_seconds\": %.4f,\n  \"run_seconds\": %.4f,\n", rep->search_seconds, rep->run_seconds);
    if (opt->check) {
        json_number(f, "  \"cv_check_relative_difference\": ", 4, rep->check_diff);
        fprintf(f, ",\n");
    }
    if (opt->check_corners) {
        json_number(f, "  \"cv_corners_largest_relative_difference\": ", 4, rep->corner_diff);
        fprintf(f, ",\n");
    }
    fprintf(f, "  \"fixed_bound\": ");
    json_array(f, rep->tables->bound, LSSVM_OUT);
    fprintf(f, ",\n  \"alpha_ratio\": ");
    json_array(f, rep->prov->alpha_ratio, LSSVM_OUT);
    if (rep->probes > 0) {
        json_number(f, ",\n  \"passivity_deficit\": ", 4, rep->passivity);
        fprintf(f, ",\n  \"passivity_probes\": %zu", rep->probes);
    }
    if (rep->test != NULL) {
        fprintf(f, ",\n  \"test\": {\n    \"file\": ");
        json_string(f, opt->test);
        fprintf(f, ",\n    \"rows\": %zu,\n    \"flagged\": %zu,\n", rep->test->n, rep->test_flagged);
        json_accuracy(f, "lssvm", &rep->lssvm_all, false);
        json_accuracy(f, "linear", &rep->linear_all, false);
        json_accuracy(f, "lssvm_inside", &rep->lssvm_inside, false);
        json_accuracy(f, "linear_inside", &rep->linear_inside, true);
        fprintf(f, "  }");
    }
    fprintf(f, "\n}\n");
    return true;
}

/* ------------------------------------------------------- figures --- */

static bool write_plot_data(const char *dir, const train_options_t *opt, const report_t *rep)
{
    char path[4200];
    bool ok = true;
    for (size_t k = 0; ok && !opt->fixed && k < opt->kind_count; k++) {
        snprintf(path, sizeof path, "%s/trace_%zu.dat", dir, k);
        FILE *f = fopen(path, "w");
        ok = f != NULL;
        for (size_t e = 0; ok && e < rep->trace_len[k]; e++) {
            fprintf(f, "%zu %.9g\n", e + 1, rep->trace[k][e]);
        }
        ok = (f != NULL) && (fclose(f) == 0) && ok;
    }
    if (ok && rep->refine_trace != NULL) {
        snprintf(path, sizeof path, "%s/refine.dat", dir);
        FILE *f = fopen(path, "w");
        ok = f != NULL;
        const size_t first = rep->trace_len[rep->best_kind];
        for (size_t e = 0; ok && e < rep->refine_len; e++) {
            fprintf(f, "%zu %.9g\n", first + e + 1, rep->refine_trace[e]);
        }
        ok = (f != NULL) && (fclose(f) == 0) && ok;
    }
    const dataset_t *set = plotted(rep);
    snprintf(path, sizeof path, "%s/rows.dat", dir);
    FILE *f = ok ? fopen(path, "w") : NULL;
    ok = f != NULL;
    for (size_t i = 0; ok && i < set->n; i++) {
        const double *row = &set->rows[i * DATASET_COLUMNS];
        for (size_t c = 0; c < DATASET_COLUMNS; c++) {
            fprintf(f, "%.9g ", row[c]);
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            fprintf(f, "%.9g%s", rep->pred[(i * LSSVM_OUT) + o], (o + 1 < LSSVM_OUT) ? " " : "\n");
        }
    }
    ok = (f != NULL) && (fclose(f) == 0) && ok;
    return ok;
}

/* The gnuplot program: columns of rows.dat are the ten CSV columns, then the
 * three predictions (11-13). */
static void write_script(FILE *g, const char *data, const train_options_t *opt, const report_t *rep)
{
    static const char *const out_label[LSSVM_OUT] = {"F_Ax (N)", "F_Az (N)", "M_A (N m)"};
    const char *set = (rep->test != NULL) ? "held-out test rows" : "training rows";
    fprintf(g, "set terminal pngcairo size 900,560 font 'DejaVu Sans,10' noenhanced\nset grid\n");
    fprintf(g, "set output '%s/%s'\n", data, figures[0]);
    fprintf(g, "set title 'tire-train: best CV MSE against evaluations (%zu rows, %zu support vectors)'\n",
            rep->train->n, rep->tables->m);
    /* candidates that break the bound limit rank at 1e3 and more: above the plot */
    fprintf(g, "set logscale y\nset yrange [:1]\nset xlabel 'fitness evaluations'\n"
               "set ylabel 'best CV MSE (z-scored outputs)'\n");
    if (opt->fixed) {
        fprintf(g, "unset logscale y\nset xrange [0:1]\nset yrange [0:1]\n"
                   "set label 1 'fixed hyperparameters (--fixed): no search' at graph 0.3, graph 0.5\n"
                   "plot -1 notitle\nunset label 1\nset autoscale\n");
    } else {
        fprintf(g, "plot ");
        for (size_t k = 0; k < opt->kind_count; k++) {
            fprintf(g, "%s'%s/trace_%zu.dat' using 1:2 with lines lw 2 title '%s'", k ? ", " : "", data, k,
                    swarm_kind_name(opt->kinds[k]));
        }
        if (rep->refine_trace != NULL) {
            fprintf(g, ", '%s/refine.dat' using 1:2 with lines lw 2 title '%s, prototypes re-placed%s'", data,
                    swarm_kind_name(opt->kinds[rep->best_kind]), rep->refined ? "" : " (not lower, not used)");
        }
        fprintf(g, "\n");
    }
    fprintf(g, "unset logscale y\nset autoscale\nunset title\n");
    fprintf(g, "set terminal pngcairo size 1300,440 font 'DejaVu Sans,10' noenhanced\n");
    fprintf(g, "set output '%s/%s'\nset multiplot layout 1,3 title 'Predicted (the core map) against true, %s'\n",
            data, figures[1], set);
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(g, "set xlabel 'true %s'\nset ylabel 'predicted %s'\n", out_label[o], out_label[o]);
        fprintf(g, "plot '%s/rows.dat' using %zu:%zu with points pt 7 ps 0.3 notitle, x with lines lw 1 notitle\n",
                data, LSSVM_IN + o + 1, DATASET_COLUMNS + o + 1);
    }
    fprintf(g, "unset multiplot\n");
    fprintf(g, "set terminal pngcairo size 2100,900 font 'DejaVu Sans,9' noenhanced\n");
    fprintf(g, "set output '%s/%s'\nset multiplot layout 3,7 title 'Residual (true - predicted) against each "
               "input, %s'\n",
            data, figures[2], set);
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        for (size_t i = 0; i < LSSVM_IN; i++) {
            fprintf(g, "set xlabel '%s'\nset ylabel '%s'\n", dataset_column_names[i], (i == 0) ? out_label[o] : "");
            fprintf(g, "plot '%s/rows.dat' using %zu:($%zu - $%zu) with points pt 7 ps 0.2 notitle\n", data, i + 1,
                    LSSVM_IN + o + 1, DATASET_COLUMNS + o + 1);
        }
    }
    fprintf(g, "unset multiplot\n");
}

/* A figure gnuplot drew in the private folder, copied into the set as DIR/NAME. */
static bool copy_figure(train_outputs_t *set, const char *from_dir, const char *to_dir, const char *name)
{
    char from[OUTFILE_PATH_MAX + 32U]; /* the private folder and a figure name */
    char to[OUTFILE_PATH_MAX];
    snprintf(from, sizeof from, "%s/%s", from_dir, name);
    snprintf(to, sizeof to, "%s/%s", to_dir, name);
    FILE *in = fopen(from, "rb");
    if (in == NULL) {
        fprintf(stderr, "tire-train: --plot: gnuplot drew no '%s'\n", name);
        return false;
    }
    FILE *out = train_output(set, to);
    char buf[65536];
    size_t got = 0;
    while (out != NULL && (got = fread(buf, 1, sizeof buf, in)) > 0) {
        (void)fwrite(buf, 1, got, out); /* a failed write is found when the set is synced */
    }
    const bool read_ok = !ferror(in);
    (void)fclose(in);
    if (!read_ok) {
        fprintf(stderr, "tire-train: --plot: cannot read '%s'\n", from);
    }
    return (out != NULL) && read_ok;
}

bool report_plot(train_outputs_t *set, const train_options_t *opt, const report_t *rep)
{
    const char *base = getenv("TMPDIR");
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/tire-train-plot-XXXXXX", (base != NULL && base[0] != '\0') ? base : "/tmp");
    if (mkdtemp(dir) == NULL) {
        fprintf(stderr, "tire-train: --plot: cannot make a folder for the plot data (%s): %s\n", dir, strerror(errno));
        return false;
    }
    bool ok = write_plot_data(dir, opt, rep);
    if (!ok) {
        fprintf(stderr, "tire-train: --plot: cannot write the plot data under %s\n", dir);
    }
    if (ok) {
        char cmd[4300];
        snprintf(cmd, sizeof cmd, "%s", gnuplot_program());
        FILE *g = popen(cmd, "w");
        ok = g != NULL;
        if (ok) {
            write_script(g, dir, opt, rep);
            const int st = pclose(g);
            ok = (st != -1) && WIFEXITED(st) && (WEXITSTATUS(st) == 0);
        }
        if (!ok) {
            fprintf(stderr, "tire-train: --plot: gnuplot failed drawing into %s\n", dir);
        }
    }
    for (size_t i = 0; ok && i < FIGURE_COUNT; i++) {
        ok = copy_figure(set, dir, opt->plot, figures[i]);
    }
    /* the data and the drawn figures live only in the private folder */
    char path[4200];
    for (size_t k = 0; k < TRAIN_OPTIMIZERS_MAX; k++) {
        snprintf(path, sizeof path, "%s/trace_%zu.dat", dir, k);
        remove(path);
    }
    static const char *const data_files[] = {"rows.dat", "refine.dat"};
    for (size_t i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, data_files[i]);
        remove(path);
    }
    for (size_t i = 0; i < FIGURE_COUNT; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, figures[i]);
        remove(path);
    }
    rmdir(dir);
    return ok;
}

void report_free(report_t *rep)
{
    for (size_t k = 0; k < TRAIN_OPTIMIZERS_MAX; k++) {
        free(rep->trace[k]);
        rep->trace[k] = NULL;
    }
    free(rep->pred);
    rep->pred = NULL;
    free(rep->refine_trace);
    rep->refine_trace = NULL;
}

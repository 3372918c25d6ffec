/* SPDX-License-Identifier: MIT */
#define _POSIX_C_SOURCE 200809L

#include "train-options.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "tirefile.h"
#include "train-emit.h"

/* Defaults (docs/training.md "Defaults", measured there). */
#define DEFAULT_BUDGET 600U
#define DEFAULT_REFINE 300U
#define DEFAULT_PARTICLES 20U
#define DEFAULT_NU 1e-2
/* The fixed-point accuracy the emitted model must state: 10 N, 10 N, 1 N m
 * are asked; 7 N on the forces also keeps the float map within 0.1 N of the
 * double one (its rounding grows with sum |alpha| like the bound: measured
 * 0.105 N on F_Az at a stated 9.2 N). */
static const double default_bound_limit[LSSVM_OUT] = {7.0, 7.0, 1.0};
/* Search box in log10: sigma 0.1 .. 100 z-units, gamma 0.1 .. 1e7. */
#define BOX_SIGMA_LO -1.0
#define BOX_SIGMA_HI 2.0
#define BOX_GAMMA_LO -1.0
#define BOX_GAMMA_HI 7.0

static const char help[] =
    "usage: tire-train --data FILE [options]\n"
    "\n"
    "  --data FILE          training CSV: dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm\n"
    "  --test FILE          held-out CSV (same columns): accuracy report vs the best linear map\n"
    "  --max-sv M           fixed-size LSSVM with M k-means prototypes (default 0: dense, one SV per row,\n"
    "                       a host-only map: --emit refuses it above --bound-limit; gen/ has 64)\n"
    "  --cv kfold:K | loo   cross-validation (default kfold:5)\n"
    "  --naive-cv           retrain per fold instead of the exact shortcut (for checks and benchmarks)\n"
    "  --check-cv           also compute the other CV (naive or exact) at the optimum: relative difference\n"
    "  --check-cv-corners   the same at every corner of the search box (2^8 points)\n"
    "  --optimizer LIST     hpso (default) | pso | random | grid, or several, comma-separated: each runs\n"
    "                       on the same budget and seed, the best optimum is used\n"
    "  --budget B           fitness evaluations per optimizer (default 600)\n"
    "  --refine R           fixed-size: then the prototypes again, in the optimum's scaled space, and R\n"
    "                       more evaluations of the best optimizer around it (default 300; 0: none)\n"
    "  --prototypes ols|kmeans  how they are placed there: orthogonal least squares over 1000 rows\n"
    "                       (default) or k-means; the search itself starts from k-means on the z-scores\n"
    "  --particles S        swarm size, and the batch of random search (default 20: two groups of 10)\n"
    "  --iterations T       t_max of the swarms (default: as many as the budget allows)\n"
    "  --target MSE         precision target: stop when the CV MSE reaches it (default 0: none)\n"
    "  --sigma-range LO:HI  search box of the length scales, z-units (default 0.1:100)\n"
    "  --gamma-range LO:HI  search box of gamma (default 0.1:1e7)\n"
    "  --linear on|off      fixed-size: a linear term in the inputs beside the kernels (default on)\n"
    "  --warp on|off        fixed-size: inputs reaching beyond 6 standard deviations enter as\n"
    "                       asinh(z) (default on)\n"
    "  --nu V               fixed-size: ridge on the prototype weights, (K_cc + V I) / gamma (default 0.01)\n"
    "  --output-weights A,B,C  weights of the F_Ax, F_Az, M_A validation MSEs in the fitness (default 1,1,1)\n"
    "  --bound-limit A,B,C  fixed-size: candidates whose fixed-point tables would state a bound above\n"
    "                       A N, B N, C N m rank behind every one that keeps them (default 7,7,1; 0: no limit);\n"
    "                       --emit refuses a model whose bound is above it\n"
    "  --fixed G,S[,S..]    skip the search: gamma G and one length scale S, or seven (one per input)\n"
    "  --seed N             shuffle, prototypes and optimizer (default 1)\n"
    "  --threads N          fitness evaluations in parallel (default: all cores; results identical)\n"
    "  --emit DIR           write DIR/tire_lssvm_model.c and DIR/tire_lssvm_vectors.h (DIR is created)\n"
    "  --name NAME          emit the map as tire_lssvm_NAME (a-z first, then a-z 0-9 _) in\n"
    "                       DIR/tire_lssvm_NAME.c, .h, _vectors.h: several tyres' maps in one image\n"
    "  --tire FILE          the tyre the data were recorded on, named in the provenance\n"
    "  --json FILE          the report as JSON\n"
    "  --plot DIR           PNG figures (gnuplot): convergence, predicted vs true, residual vs input (DIR\n"
    "                       is created)\n"
    "  --quiet              no progress on stderr\n"
    "  -h, --help           this text; --version: the program's version and the trainer version its\n"
    "                       models name\n"
    "\n"
    "Kernel K = exp(-sum_i (z_i - z'_i)^2 / (2 sigma_i^2)), z the z-scored inputs, one length scale\n"
    "sigma_i per input shared by the three outputs (LS-SVMlab sig2 = 2 sigma^2 per input).\n"
    "Fitness: mean over folds of the validation MSE of the z-scored outputs (paper eq. 9).\n"
    "The search runs over log10 sigma_1..7 and log10 gamma.\n"
    "Exit status: 0 trained (and emitted), 1 bad data or an unwritable output (nothing emitted),\n"
    "2 a usage error.\n";

enum {
    OPT_DATA, OPT_TEST, OPT_MAX_SV, OPT_CV, OPT_NAIVE_CV, OPT_CHECK_CV, OPT_CHECK_CV_CORNERS, OPT_OPTIMIZER,
    OPT_BUDGET, OPT_REFINE, OPT_PROTOTYPES, OPT_PARTICLES, OPT_ITERATIONS, OPT_TARGET, OPT_SIGMA_RANGE,
    OPT_GAMMA_RANGE, OPT_LINEAR, OPT_WARP, OPT_NU, OPT_OUTPUT_WEIGHTS, OPT_BOUND_LIMIT, OPT_FIXED, OPT_SEED, OPT_THREADS, OPT_EMIT,
    OPT_JSON, OPT_PLOT, OPT_QUIET, OPT_NAME, OPT_TIRE, OPT_COUNT
};
static const cli_option_t options[OPT_COUNT] = {
    [OPT_DATA] = {"data", true},
    [OPT_TEST] = {"test", true},
    [OPT_MAX_SV] = {"max-sv", true},
    [OPT_CV] = {"cv", true},
    [OPT_NAIVE_CV] = {"naive-cv", false},
    [OPT_CHECK_CV] = {"check-cv", false},
    [OPT_CHECK_CV_CORNERS] = {"check-cv-corners", false},
    [OPT_OPTIMIZER] = {"optimizer", true},
    [OPT_BUDGET] = {"budget", true},
    [OPT_REFINE] = {"refine", true},
    [OPT_PROTOTYPES] = {"prototypes", true},
    [OPT_PARTICLES] = {"particles", true},
    [OPT_ITERATIONS] = {"iterations", true},
    [OPT_TARGET] = {"target", true},
    [OPT_SIGMA_RANGE] = {"sigma-range", true},
    [OPT_GAMMA_RANGE] = {"gamma-range", true},
    [OPT_LINEAR] = {"linear", true},
    [OPT_WARP] = {"warp", true},
    [OPT_NU] = {"nu", true},
    [OPT_OUTPUT_WEIGHTS] = {"output-weights", true},
    [OPT_BOUND_LIMIT] = {"bound-limit", true},
    [OPT_FIXED] = {"fixed", true},
    [OPT_SEED] = {"seed", true},
    [OPT_THREADS] = {"threads", true},
    [OPT_EMIT] = {"emit", true},
    [OPT_JSON] = {"json", true},
    [OPT_PLOT] = {"plot", true},
    [OPT_QUIET] = {"quiet", false},
    [OPT_NAME] = {"name", true},
    [OPT_TIRE] = {"tire", true},
};
/* It reads data, not a model: --version names the trainer its models' provenance starts with. */
static const cli_program_t program = {"tire-train", help, options, OPT_COUNT,
                                      "emits models as: " TRAINER_VERSION " (their provenance comment names it)\n", false};

static void fail_usage(const char *what, const char *arg)
{
    fprintf(stderr, "tire-train: ");
    fprintf(stderr, what, arg);
    fprintf(stderr, " (try --help)\n");
    exit(TRAIN_EXIT_USAGE);
}

/* --name: a C identifier's tail, so that tire_lssvm_NAME is a symbol and a file name. */
static void check_name(const char *val)
{
    size_t n = strlen(val);
    bool ok = n >= 1 && n <= 32 && val[0] >= 'a' && val[0] <= 'z' && strcmp(val, "default") != 0 &&
              strcmp(val, "model") != 0 && strcmp(val, "vectors") != 0;
    for (size_t i = 0; ok && i < n; i++) {
        ok = (val[i] >= 'a' && val[i] <= 'z') || (val[i] >= '0' && val[i] <= '9') || val[i] == '_';
    }
    if (!ok) {
        fail_usage("--name: '%s' is not a name: a-z first, then a-z, 0-9 or _, up to 32 characters (not "
                   "'default', 'model' or 'vectors')", val);
    }
}

static double number(const char *opt, const char *text, double lo, double hi)
{
    return cli_option_number("tire-train", opt, text, lo, hi);
}

static double whole(const char *opt, const char *text, double lo, double hi)
{
    return cli_option_whole("tire-train", opt, text, lo, hi);
}

/* "LO:HI" with lo < hi inside [min, max], as log10 bounds. */
static void parse_range(const char *opt, const char *val, double min, double max, double *lo, double *hi)
{
    const char *colon = strchr(val, ':');
    if (colon == NULL) {
        char msg[300];
        snprintf(msg, sizeof msg, "%s takes LO:HI, not '%s'", opt, val);
        fail_usage("%s", msg);
    }
    char a[64];
    snprintf(a, sizeof a, "%.*s", (int)(colon - val), val);
    const double l = number(opt, a, min, max);
    const double h = number(opt, colon + 1, min, max);
    if (!(h > l)) {
        fail_usage("the range '%s' must have LO < HI", val);
    }
    *lo = log10(l);
    *hi = log10(h);
}

/* --fixed G,S or G,S1,..,S7 */
static void parse_fixed(const char *val, lssvm_hyper_t *h)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", val);
    char *parts[LSSVM_IN + 2];
    size_t count = 0;
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        if (count == LSSVM_IN + 1) {
            fail_usage("--fixed takes GAMMA,SIGMA or GAMMA and seven SIGMAs, not '%s'", val);
        }
        parts[count++] = tok;
    }
    if (count != 2 && count != LSSVM_IN + 1) {
        fail_usage("--fixed takes GAMMA,SIGMA or GAMMA and seven SIGMAs, not '%s'", val);
    }
    const double g = number("--fixed", parts[0], 1e-6, 1e12);
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        h->gamma[o] = g;
    }
    for (size_t i = 0; i < LSSVM_IN; i++) {
        h->sigma[i] = number("--fixed", parts[(count == 2) ? 1 : (i + 1)], 1e-4, 1e4);
    }
}

/* A,B,C: three non-negative numbers. */
static void parse_three(const char *opt, const char *val, double w[LSSVM_OUT])
{
    size_t commas = 0;
    for (const char *c = val; *c != '\0'; c++) {
        commas += (*c == ',') ? 1U : 0U;
    }
    if (commas != LSSVM_OUT - 1) {
        char msg[300];
        snprintf(msg, sizeof msg, "%s takes three numbers A,B,C, not '%s'", opt, val);
        fail_usage("%s", msg);
    }
    char buf[256];
    snprintf(buf, sizeof buf, "%s", val);
    char *field = buf;
    for (size_t k = 0; k < LSSVM_OUT; k++) {
        char *comma = strchr(field, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        w[k] = number(opt, field, 0.0, 1e6);
        field = (comma != NULL) ? comma + 1 : field;
    }
}

/* --output-weights A,B,C: three non-negative weights, not all zero, scaled to sum to 3. */
static void parse_weights(const char *val, double w[LSSVM_OUT])
{
    parse_three("--output-weights", val, w);
    const double sum = w[0] + w[1] + w[2];
    if (!(sum > 0.0)) {
        fail_usage("--output-weights: '%s' weighs no output", val);
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        w[o] *= (double)LSSVM_OUT / sum;
    }
}

static void parse_optimizers(const char *val, train_options_t *o)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", val);
    o->kind_count = 0;
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        swarm_kind_t k;
        if (!swarm_kind_parse(tok, &k)) {
            fail_usage("unknown optimizer '%s' (hpso, pso, random, grid)", tok);
        }
        for (size_t i = 0; i < o->kind_count; i++) {
            if (o->kinds[i] == k) {
                fail_usage("optimizer '%s' given twice", tok);
            }
        }
        o->kinds[o->kind_count++] = k;
    }
    if (o->kind_count == 0) {
        fail_usage("--optimizer needs a name, not '%s'", val);
    }
}

/* The settings that shape the model, for the provenance comment: no paths
 * and no thread count, so regenerating elsewhere gives the same bytes. */
static void describe_command(train_options_t *o)
{
    char cv[32];
    if (o->folds) {
        snprintf(cv, sizeof cv, "kfold:%zu", o->folds);
    } else {
        snprintf(cv, sizeof cv, "loo");
    }
    size_t len = 0;
    const size_t size = sizeof o->command;
    int w = snprintf(o->command, size, "tire-train --max-sv %zu --cv %s%s --seed %llu", o->max_sv, cv,
                     o->naive ? " --naive-cv" : "", (unsigned long long)o->seed);
    len = (w > 0) ? (size_t)w : 0;
    if (o->max_sv > 0 && len < size) {
        w = snprintf(o->command + len, size - len, " --linear %s --warp %s --nu %g", o->linear ? "on" : "off",
                     o->warp ? "on" : "off", o->nu);
        len += (w > 0) ? (size_t)w : 0;
    }
    if (len < size) {
        w = snprintf(o->command + len, size - len, " --output-weights %g,%g,%g", o->output_weight[0],
                     o->output_weight[1], o->output_weight[2]);
        len += (w > 0) ? (size_t)w : 0;
    }
    if (o->max_sv > 0 && len < size) {
        w = snprintf(o->command + len, size - len, " --bound-limit %g,%g,%g", o->bound_limit[0], o->bound_limit[1],
                     o->bound_limit[2]);
        len += (w > 0) ? (size_t)w : 0;
    }
    if (o->fixed && len < size) {
        w = snprintf(o->command + len, size - len, " --fixed %.17g", o->fixed_hyper.gamma[0]);
        len += (w > 0) ? (size_t)w : 0;
        for (size_t i = 0; i < LSSVM_IN && len < size; i++) {
            w = snprintf(o->command + len, size - len, ",%.17g", o->fixed_hyper.sigma[i]);
            len += (w > 0) ? (size_t)w : 0;
        }
        return;
    }
    for (size_t k = 0; k < o->kind_count && len < size; k++) {
        w = snprintf(o->command + len, size - len, "%s%s", (k == 0) ? " --optimizer " : ",", swarm_kind_name(o->kinds[k]));
        len += (w > 0) ? (size_t)w : 0;
    }
    if (len < size) {
        snprintf(o->command + len, size - len,
                 " --budget %zu --refine %zu --prototypes %s --particles %zu --iterations %zu --target %g"
                 " --sigma-range %g:%g --gamma-range %g:%g",
                 o->budget, o->max_sv ? o->refine : 0U, (o->prototypes == TRAIN_PROTOTYPES_OLS) ? "ols" : "kmeans",
                 o->particles, o->iterations, o->target, pow(10.0, o->lo[0]), pow(10.0, o->hi[0]),
                 pow(10.0, o->lo[TRAIN_DIM_GAMMA]), pow(10.0, o->hi[TRAIN_DIM_GAMMA]));
    }
}

/* The defaults of docs/training.md "Defaults". */
static void set_defaults(train_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->folds = 5;
    o->kinds[0] = SWARM_HPSO;
    o->kind_count = 1;
    o->particles = DEFAULT_PARTICLES;
    o->budget = DEFAULT_BUDGET;
    o->refine = DEFAULT_REFINE;
    o->nu = DEFAULT_NU;
    o->linear = true;
    o->warp = true;
    for (size_t k = 0; k < LSSVM_OUT; k++) {
        o->output_weight[k] = 1.0;
        o->bound_limit[k] = default_bound_limit[k];
    }
    o->seed = 1;
    for (size_t i = 0; i < LSSVM_IN; i++) {
        o->lo[i] = BOX_SIGMA_LO;
        o->hi[i] = BOX_SIGMA_HI;
    }
    o->lo[TRAIN_DIM_GAMMA] = BOX_GAMMA_LO;
    o->hi[TRAIN_DIM_GAMMA] = BOX_GAMMA_HI;
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    o->threads = (cores > 0) ? (unsigned)cores : 1U;
}

static void parse_cv(const char *val, train_options_t *o)
{
    if (strcmp(val, "loo") == 0) {
        o->folds = 0;
    } else if (strncmp(val, "kfold:", 6) == 0) {
        o->folds = (size_t)whole("--cv", val + 6, 2, 100);
    } else {
        fail_usage("--cv takes kfold:K or loo, not '%s'", val);
    }
}

static bool on_off(const char *opt, const char *val)
{
    if (strcmp(val, "on") != 0 && strcmp(val, "off") != 0) {
        fprintf(stderr, "tire-train: %s takes on or off, not '%s' (try --help)\n", opt, val);
        exit(TRAIN_EXIT_USAGE);
    }
    return strcmp(val, "on") == 0;
}

static void parse_prototypes(const char *val, train_options_t *o)
{
    if (strcmp(val, "ols") == 0) {
        o->prototypes = TRAIN_PROTOTYPES_OLS;
    } else if (strcmp(val, "kmeans") == 0) {
        o->prototypes = TRAIN_PROTOTYPES_KMEANS;
    } else {
        fail_usage("--prototypes takes ols or kmeans, not '%s'", val);
    }
}

/* --sigma-range LO:HI: one box for all seven length scales. */
static void parse_sigma_range(const char *val, train_options_t *o)
{
    double lo = 0.0;
    double hi = 0.0;
    parse_range("--sigma-range", val, 1e-4, 1e4, &lo, &hi);
    for (size_t k = 0; k < LSSVM_IN; k++) {
        o->lo[k] = lo;
        o->hi[k] = hi;
    }
}

/* Option k of the table with its value (NULL for a flag) into o. */
static void apply(int k, const char *val, train_options_t *o)
{
    char opt[32];
    snprintf(opt, sizeof opt, "--%s", options[k].name);
    switch (k) {
    case OPT_DATA: o->data = val; break;
    case OPT_TEST: o->test = val; break;
    case OPT_MAX_SV: o->max_sv = (size_t)whole(opt, val, 0, 4096); break;
    case OPT_CV: parse_cv(val, o); break;
    case OPT_NAIVE_CV: o->naive = true; break;
    case OPT_CHECK_CV: o->check = true; break;
    case OPT_CHECK_CV_CORNERS: o->check_corners = true; break;
    case OPT_OPTIMIZER: parse_optimizers(val, o); break;
    case OPT_BUDGET: o->budget = (size_t)whole(opt, val, 4, 1e7); break;
    case OPT_REFINE: o->refine = (size_t)whole(opt, val, 0, 1e7); break;
    case OPT_PROTOTYPES: parse_prototypes(val, o); break;
    case OPT_PARTICLES: o->particles = (size_t)whole(opt, val, 4, 1000); break;
    case OPT_ITERATIONS: o->iterations = (size_t)whole(opt, val, 1, 100000); break;
    case OPT_TARGET: o->target = number(opt, val, 0, 1e9); break;
    case OPT_SIGMA_RANGE: parse_sigma_range(val, o); break;
    case OPT_GAMMA_RANGE: parse_range(opt, val, 1e-6, 1e12, &o->lo[TRAIN_DIM_GAMMA], &o->hi[TRAIN_DIM_GAMMA]); break;
    case OPT_LINEAR: o->linear = on_off(opt, val); break;
    case OPT_WARP: o->warp = on_off(opt, val); break;
    case OPT_NU: o->nu = number(opt, val, 1e-12, 1e3); break;
    case OPT_OUTPUT_WEIGHTS: parse_weights(val, o->output_weight); break;
    case OPT_BOUND_LIMIT: parse_three(opt, val, o->bound_limit); break;
    case OPT_FIXED:
        o->fixed = true;
        parse_fixed(val, &o->fixed_hyper);
        break;
    case OPT_SEED: o->seed = (uint64_t)whole(opt, val, 0, 9007199254740992.0); break;
    case OPT_THREADS: o->threads = (unsigned)whole(opt, val, 1, 64); break;
    case OPT_EMIT: o->emit = val; break;
    case OPT_NAME: o->name = val; check_name(val); break;
    case OPT_TIRE: {
        tirefile_t t;
        if (!tirefile_read("tire-train", val, &t)) {
            exit(TRAIN_EXIT_USAGE);
        }
        o->tire = val;
        snprintf(o->tire_name, sizeof o->tire_name, "%s", t.name);
        break;
    }
    case OPT_JSON: o->json = val; break;
    case OPT_PLOT: o->plot = val; break;
    default: o->quiet = true; break;
    }
}

void train_parse(int argc, char **argv, train_options_t *o)
{
    set_defaults(o);
    const char *val = NULL;
    int first = 0;
    int k;
    while ((k = cli_next_option(&program, argc, argv, &val, &first)) != CLI_END) {
        apply(k, val, o);
    }
    cli_no_operands(&program, argc, argv, first);
    if (o->data == NULL) {
        fail_usage("--data FILE is required%s", "");
    }
    o->fixed_hyper.nu = o->nu;
    o->fixed_hyper.linear = (o->max_sv > 0) && o->linear;
    describe_command(o);
}

/*
 * tire-datagen - training and test data for the spring-damper map from the
 * reference sidewall model (DESIGN.md section 3).
 *
 * The inputs are states the ring model really visits: the steady states of
 * the rig sweeps (all five soils, 60-240 kPa, 1-8 kN, slip -0.3..0.6; a
 * tenth of the rows) and random rig and vehicle-mode manoeuvres (load and
 * slip ramps, pitch-like load oscillation) stepped at 1 ms on the sidewall
 * link with the link state recorded every 4 ms. Each drawn state is perturbed
 * so the map also sees its neighbourhood. Outputs are the sidewall forces plus
 * Gaussian noise of 1 % of each output's standard deviation. Test data come
 * from manoeuvres that the training data never saw. Seeded: same bytes on
 * every run and platform with IEEE-754 double and a correctly rounded libm.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "rng.h"
#include "sidewall.h"
#include "tire.h"

#define EXIT_USAGE 2
#define RUN_TICKS 600U   /* 0.6 s per manoeuvre at 1 ms: covers the 0.2 s slow mode's onset */
#define RECORD_EVERY 4U  /* ticks */
#define PRESSURE_MIN_KPA 60.0
#define PRESSURE_MAX_KPA 240.0
#define STATES_PER_RUN (RUN_TICKS / RECORD_EVERY)

static const char usage[] =
    "usage: tire-datagen [--samples N] [--test-samples M] [--seed S] [--noise F]\n"
    "                    [--out FILE] [--test-out FILE]\n"
    "\n"
    "  --samples N       training rows (default 3000)\n"
    "  --test-samples M  held-out rows from separate manoeuvres (default 1000; 0: none)\n"
    "  --seed S          generator seed (default 1)\n"
    "  --noise F         output noise, fraction of each output's std (default 0.01)\n"
    "  --out FILE        training CSV (default stdout)\n"
    "  --test-out FILE   test CSV (needed when --test-samples > 0 and --out is a file)\n"
    "\n"
    "CSV columns: dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm\n";

typedef struct {
    double x[7];
} state_t;

/* One random manoeuvre; appends STATES_PER_RUN link states to pool. */
static void record_run(rng_t *r, state_t *pool)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.soil = *tire_soil_preset((tire_soil_id_t)rng_below(r, TIRE_SOIL_COUNT));
    cfg.link = sidewall_link();
    tire_model_t m;
    (void)tire_init(&m, &cfg);
    const double p = PRESSURE_MIN_KPA + ((PRESSURE_MAX_KPA - PRESSURE_MIN_KPA) * rng_uniform(r));
    const double v = 0.5 + (3.5 * rng_uniform(r));
    const double load0 = 1000.0 + (7000.0 * rng_uniform(r));
    const double slip0 = -0.3 + (0.9 * rng_uniform(r));
    const double load1 = 1000.0 + (7000.0 * rng_uniform(r));
    const double slip1 = -0.3 + (0.9 * rng_uniform(r));
    const int oscillate = rng_uniform(r) < 0.4; /* else a ramp */
    const double amp = 0.1 + (0.3 * rng_uniform(r));
    const double freq = 0.5 + (3.5 * rng_uniform(r));
    /* Loads and slips change over 30-150 ms, as a vehicle's do: an
     * instantaneous kN step would fill the data with 1 ms transients no
     * vehicle input produces. */
    const double ramp_s = 0.03 + (0.12 * rng_uniform(r));
    size_t n = 0;
    for (unsigned k = 0; k < RUN_TICKS; k++) {
        const double t = k * 1e-3;
        double load = load1;
        double slip = slip1;
        if (k == 0U) {
            load = load0;
            slip = slip0;
        } else if (oscillate) {
            load = load0 * (1.0 + (amp * sin(6.283185307179586 * freq * t)));
            slip = slip0 + ((slip1 - slip0) * 0.5 * (1.0 - cos(6.283185307179586 * freq * 0.5 * t)));
        } else if (t < ramp_s) {
            const double w = 0.5 * (1.0 - cos(3.141592653589793 * t / ramp_s)); /* raised cosine */
            load = load0 + ((load1 - load0) * w);
            slip = slip0 + ((slip1 - slip0) * w);
        }
        tire_input_t in;
        tire_output_t out;
        (void)tire_input_from_slip(&m, (tire_real_t)v, (tire_real_t)slip, (tire_real_t)load, (tire_real_t)p, &in);
        (void)tire_step(&m, &in, &out);
        if ((k % RECORD_EVERY) == 0U) {
            tire_link_state_t ls;
            (void)tire_link_state_now(&m, &ls);
            for (int i = 0; i < 3; i++) {
                pool[n].x[i] = (double)ls.q[i];
                pool[n].x[3 + i] = (double)ls.u[i];
            }
            pool[n].x[6] = p;
            n++;
        }
    }
}

/* The steady states of the paper's rig sweeps: every soil, 60-240 kPa,
 * 1-8 kN, slip -0.3..0.6. Random manoeuvres rarely reach these corners
 * (8 kN braking needs 5 kN through the link). Returns the count. */
#define SWEEP_PRESSURES 4U
#define SWEEP_LOADS 8U
#define SWEEP_SLIPS 10U
#define SWEEP_STATES (TIRE_SOIL_COUNT * SWEEP_PRESSURES * SWEEP_LOADS * SWEEP_SLIPS)
static size_t record_sweeps(state_t *pool)
{
    static const double pressures[SWEEP_PRESSURES] = {60.0, 110.0, 170.0, 240.0};
    size_t n = 0;
    for (unsigned soil = 0; soil < TIRE_SOIL_COUNT; soil++) {
        for (unsigned ip = 0; ip < SWEEP_PRESSURES; ip++) {
            for (unsigned il = 0; il < SWEEP_LOADS; il++) {
                for (unsigned is = 0; is < SWEEP_SLIPS; is++) {
                    tire_config_t cfg;
                    tire_config_default(&cfg);
                    cfg.soil = *tire_soil_preset((tire_soil_id_t)soil);
                    cfg.link = sidewall_link();
                    tire_model_t m;
                    tire_input_t in;
                    tire_output_t out;
                    tire_link_state_t ls;
                    (void)tire_init(&m, &cfg);
                    (void)tire_input_from_slip(&m, TIRE_R(1.0), (tire_real_t)(-0.3 + (0.1 * is)),
                                               (tire_real_t)(1000.0 * (il + 1)), (tire_real_t)pressures[ip], &in);
                    (void)tire_step(&m, &in, &out); /* placed at its static equilibrium */
                    (void)tire_link_state_now(&m, &ls);
                    for (int i = 0; i < 3; i++) {
                        pool[n].x[i] = (double)ls.q[i];
                        pool[n].x[3 + i] = (double)ls.u[i];
                    }
                    pool[n].x[6] = pressures[ip];
                    n++;
                }
            }
        }
    }
    return n;
}

/* n rows drawn from pool (a fraction `first_share` from its first first_n
 * states, the rest from the others), perturbed, with noisy sidewall outputs. */
static void draw(rng_t *r, const state_t *pool, size_t first_n, double first_share, size_t pool_n,
                 const double spread[7], size_t n, double noise, double *rows)
{
    for (size_t i = 0; i < n; i++) {
        const bool first = (first_n > 0) && (rng_uniform(r) < first_share);
        const state_t *s = first ? &pool[rng_below(r, first_n)] : &pool[first_n + rng_below(r, pool_n - first_n)];
        double *row = &rows[i * 10];
        for (int d = 0; d < 6; d++) {
            row[d] = s->x[d] + (0.1 * spread[d] * rng_normal(r));
        }
        row[6] = fmin(PRESSURE_MAX_KPA, fmax(PRESSURE_MIN_KPA, s->x[6] + (5.0 * rng_normal(r))));
        sidewall_forces(row, &row[7]);
    }
    /* 1 % of each output's standard deviation over these rows */
    for (size_t o = 7; o < 10; o++) {
        double mean = 0.0;
        double sq = 0.0;
        for (size_t i = 0; i < n; i++) {
            mean += rows[(i * 10) + o];
        }
        mean /= (double)n;
        for (size_t i = 0; i < n; i++) {
            const double d = rows[(i * 10) + o] - mean;
            sq += d * d;
        }
        const double sd = sqrt(sq / (double)n);
        for (size_t i = 0; i < n; i++) {
            rows[(i * 10) + o] += noise * sd * rng_normal(r);
        }
    }
}

static void pool_spread(const state_t *pool, size_t n, double spread[7])
{
    for (int d = 0; d < 7; d++) {
        double mean = 0.0;
        double sq = 0.0;
        for (size_t i = 0; i < n; i++) {
            mean += pool[i].x[d];
        }
        mean /= (double)n;
        for (size_t i = 0; i < n; i++) {
            sq += (pool[i].x[d] - mean) * (pool[i].x[d] - mean);
        }
        spread[d] = sqrt(sq / (double)n);
    }
}

static bool to_stdout(const char *path)
{
    return (path == NULL) || (strcmp(path, "-") == 0);
}

/* Writes rows to path.tmp (put in place by commit_csv: never a half-written
 * file) or to stdout. */
static int write_csv(const char *path, const double *rows, size_t n)
{
    char tmp[4096];
    FILE *f = stdout;
    if (!to_stdout(path)) {
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        f = fopen(tmp, "w");
        if (f == NULL) {
            fprintf(stderr, "tire-datagen: cannot write '%s': %s\n", tmp, strerror(errno));
            return 1;
        }
    }
    fprintf(f, "dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm\n");
    for (size_t i = 0; i < n; i++) {
        const double *row = &rows[i * 10];
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", row[0], row[1], row[2], row[3], row[4],
                row[5], row[6], row[7], row[8], row[9]);
    }
    if (f != stdout) {
        if (fclose(f) != 0) {
            fprintf(stderr, "tire-datagen: cannot write '%s': %s\n", tmp, strerror(errno));
            remove(tmp);
            return 1;
        }
    } else if (fflush(f) != 0) {
        return 1;
    }
    return 0;
}

/* Renames path.tmp into place (keep) or removes it. */
static int commit_csv(const char *path, bool keep)
{
    if (to_stdout(path)) {
        return 0;
    }
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (!keep) {
        remove(tmp);
        return 0;
    }
    if (rename(tmp, path) != 0) {
        fprintf(stderr, "tire-datagen: cannot write '%s': %s\n", path, strerror(errno));
        remove(tmp);
        return 1;
    }
    return 0;
}

/* Whether path (unless stdout) can be written through path.tmp and replaced. */
static bool replaceable(const char *path)
{
    return to_stdout(path) || cli_replaceable("tire-datagen", path, "checked before anything is written");
}

static double option_number(const char *opt, const char *text, double lo, double hi)
{
    return cli_option_number("tire-datagen", opt, text, lo, hi);
}

int main(int argc, char **argv)
{
    size_t n_train = 3000;
    size_t n_test = 1000;
    uint64_t seed = 1;
    double noise = 0.01;
    const char *out = NULL;
    const char *test_out = NULL;
    for (int i = 1; i < argc; i++) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            fputs(usage, stdout);
            return 0;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "tire-datagen: option '%s' needs a value (try --help)\n", opt);
            return EXIT_USAGE;
        }
        const char *val = argv[++i];
        if (strcmp(opt, "--samples") == 0) {
            n_train = (size_t)cli_option_whole("tire-datagen", opt, val, 10, 1e6);
        } else if (strcmp(opt, "--test-samples") == 0) {
            n_test = (size_t)cli_option_whole("tire-datagen", opt, val, 0, 1e6);
        } else if (strcmp(opt, "--seed") == 0) {
            seed = (uint64_t)cli_option_whole("tire-datagen", opt, val, 0, 9007199254740992.0);
        } else if (strcmp(opt, "--noise") == 0) {
            noise = option_number(opt, val, 0, 1);
        } else if (strcmp(opt, "--out") == 0) {
            out = val;
        } else if (strcmp(opt, "--test-out") == 0) {
            test_out = val;
        } else {
            fprintf(stderr, "tire-datagen: unknown option '%s' (try --help)\n", opt);
            return EXIT_USAGE;
        }
    }
    if (n_test > 0 && test_out == NULL) {
        if (out == NULL || strcmp(out, "-") == 0) {
            n_test = 0; /* stdout carries the training rows only */
        } else {
            fprintf(stderr, "tire-datagen: --test-samples needs --test-out FILE (or --test-samples 0)\n");
            return EXIT_USAGE;
        }
    }
    /* One destination for both sets would hold the test rows only (or two CSVs in one). */
    if (n_test > 0 && (to_stdout(out) ? to_stdout(test_out) : (strcmp(out, test_out) == 0))) {
        fprintf(stderr, "tire-datagen: --out and --test-out must be different files, both are '%s'\n",
                to_stdout(out) ? "-" : out);
        return EXIT_USAGE;
    }
    if (n_test > 0 && !to_stdout(out) && !to_stdout(test_out)) {
        char out_tmp[4096];
        char test_tmp[4096];
        snprintf(out_tmp, sizeof out_tmp, "%s.tmp", out);
        snprintf(test_tmp, sizeof test_tmp, "%s.tmp", test_out);
        if (cli_same_file(out, test_out)) {
            fprintf(stderr, "tire-datagen: --out and --test-out must be different files, '%s' and '%s' are one file\n",
                    out, test_out);
            return EXIT_USAGE;
        }
        if (cli_same_file(out_tmp, test_out) || cli_same_file(test_tmp, out)) {
            fprintf(stderr, "tire-datagen: --out and --test-out must not be each other's temporary FILE.tmp ('%s', '%s')\n",
                    out, test_out);
            return EXIT_USAGE;
        }
    }
    /* Both files or neither: every target is checked before a row is written
     * (a directory in the way of --test-out used to be found only after the
     * training file had been replaced). */
    if (!replaceable(out) || (n_test > 0 && !replaceable(test_out))) {
        return 1;
    }
    /* Manoeuvres: enough that each drawn state is rarely drawn twice. */
    const size_t runs_train = 60 + (n_train / 25);
    const size_t runs_test = (n_test > 0) ? (20 + (n_test / 25)) : 0;
    /* pool: [rig-sweep steady states][training manoeuvres][test manoeuvres] */
    state_t *pool = malloc((SWEEP_STATES + ((runs_train + runs_test) * STATES_PER_RUN)) * sizeof *pool);
    double *rows = malloc((n_train + n_test) * 10 * sizeof *rows);
    if (pool == NULL || rows == NULL) {
        fprintf(stderr, "tire-datagen: out of memory\n");
        return 1;
    }
    rng_t r;
    rng_seed(&r, seed);
    const size_t sweeps = record_sweeps(pool);
    for (size_t k = 0; k < runs_train + runs_test; k++) {
        record_run(&r, &pool[sweeps + (k * STATES_PER_RUN)]);
        if ((k + 1) % 100 == 0) {
            fprintf(stderr, "tire-datagen: %zu/%zu manoeuvres\n", k + 1, runs_train + runs_test);
        }
    }
    const size_t pool_train = sweeps + (runs_train * STATES_PER_RUN);
    double spread[7];
    pool_spread(&pool[sweeps], pool_train - sweeps, spread); /* the manoeuvres' spread of states */
    /* a tenth of the training rows around the sweep states */
    draw(&r, pool, sweeps, 0.1, pool_train, spread, n_train, noise, rows);
    int rc = write_csv(out, rows, n_train);
    if (rc == 0 && n_test > 0) {
        draw(&r, &pool[pool_train], 0, 0.0, runs_test * STATES_PER_RUN, spread, n_test, noise, &rows[n_train * 10]);
        rc = write_csv(test_out, &rows[n_train * 10], n_test);
    }
    /* Both files or neither. */
    if (rc == 0) {
        rc = commit_csv(out, true);
        rc = (rc == 0 && n_test > 0) ? commit_csv(test_out, true) : rc;
    } else {
        (void)commit_csv(out, false);
        (void)commit_csv(n_test > 0 ? test_out : NULL, false);
    }
    if (rc == 0) {
        fprintf(stderr, "tire-datagen: %zu training rows from %zu manoeuvres, %zu test rows from %zu others, seed %llu\n",
                n_train, runs_train, n_test, runs_test, (unsigned long long)seed);
    }
    free(pool);
    free(rows);
    return rc;
}

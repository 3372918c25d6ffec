/* SPDX-License-Identifier: MIT */
/*
 * tire-datagen - training and test data for the spring-damper map from the
 * reference sidewall model (tools/lib/sidewall.h, docs/training.md "Training data").
 *
 * The inputs are states the ring model really visits: the steady states of
 * the rig sweeps (all five soils, 60-240 kPa, 1-8 kN, slip -0.3..0.6; a
 * tenth of the rows) and random manoeuvres stepped at 0.1 ms on the sidewall
 * link with the link state recorded every 2 ms: smooth load and slip ramps,
 * pitch-like load oscillation, and what a vehicle bus delivers - inputs held
 * for 10 ms frames (zero-order hold) with load ramps of 20-100 ms, slip
 * changes within 100 ms, load oscillation up to 20 Hz, wheel-speed ripple and
 * drive-torque ripple at 10-40 Hz. Each drawn state is perturbed so the map
 * also sees its neighbourhood. Outputs are the sidewall forces plus Gaussian
 * noise of 1 % of each output's standard deviation. Test data come from
 * manoeuvres that the training data never saw. Seeded: same bytes on every
 * run and platform with IEEE-754 double and a correctly rounded libm.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "outfile.h"
#include "rng.h"
#include "sidewall.h"
#include "tire.h"
#include "tirefile.h"

#define EXIT_USAGE 2
/* 0.1 ms: ten steps per time constant of the link's fast mode (-5.8e3 1/s),
 * so the recorded transients are the link's, not the integrator's. */
#define FINE_STEP_S 1e-4
#define RUN_STEPS 6000U    /* 0.6 s per manoeuvre: covers the 0.2 s slow mode's onset */
#define RECORD_EVERY 20U   /* steps: a state every 2 ms */
#define FRAME_S 0.01       /* the bus input cycle: inputs held for 10 ms */
#define PRESSURE_MIN_KPA 60.0
#define PRESSURE_MAX_KPA 240.0
#define STATES_PER_RUN (RUN_STEPS / RECORD_EVERY)
/* The most a tractor drivetrain accelerates a wheel: 100 rad/s^2 is 36 m/s^2
 * at the tread (an assumption, generous: field tractors reach a few m/s^2). */
#define WHEEL_ACCEL_MAX 100.0
/* The steepest load change a wheel's load signal carries: 1 kN per 10 ms
 * frame, the slope of a 15 Hz +-1 kN oscillation (tools/scenarios). */
#define LOAD_RATE_MAX (1.0e5 * g_load_scale)
/* The tyre the data are recorded on (--tire; Table 1's by default), its
 * sidewall, and its rated load over Table 1's 4.4 kN: the loads, their
 * swings and rates scale with it (1 for Table 1: gen/'s data unchanged). */
static tirefile_t g_tire;
static sidewall_tyre_t g_sidewall;
static double g_load_scale = 1.0;
#define WHEEL_RADIUS_M ((double)g_tire.wheel.radius_m)
#define WHEEL_INERTIA_KGM2 ((double)(g_tire.wheel.rim_inertia_kgm2 + g_tire.wheel.ring_inertia_kgm2))
#define TWO_PI 6.283185307179586

static const char help[] =
    "usage: tire-datagen [--samples N] [--test-samples M] [--seed S] [--noise F]\n"
    "                    [--out FILE] [--test-out FILE] [--tire FILE]\n"
    "\n"
    "  --samples N       training rows, 10 .. 1e6 (default 3000)\n"
    "  --test-samples M  held-out rows from separate manoeuvres, 0 .. 1e6 (default 1000; 0: none)\n"
    "  --seed S          generator seed, 0 .. 2^53 (default 1)\n"
    "  --noise F         output noise, fraction of each output's standard deviation, 0 .. 1 (default 0.01)\n"
    "  --out FILE        training CSV (default stdout, also '-')\n"
    "  --test-out FILE   test CSV (needed when --test-samples > 0 and --out is a file)\n"
    "  --tire FILE       the tyre: the wheel the states are recorded on and the sidewall scaled to\n"
    "                    its linear link, rated pressure and radius; loads scaled to its rated load\n"
    "                    (docs/tire-file.md; default: Table 1's tyre, tires/table1.tire)\n"
    "  -h, --help        this text; --version: the program's version\n"
    "\n"
    "CSV columns: dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm\n"
    "(the link's deflections and rates, ring minus rim, in m, rad, m/s, rad/s; pressure kPa;\n"
    "the sidewall's forces N and moment N m). Both files are written, or neither.\n"
    "Exit status: 0 written, 1 an output cannot be written, 2 a usage error.\n";

enum { OPT_SAMPLES, OPT_TEST_SAMPLES, OPT_SEED, OPT_NOISE, OPT_OUT, OPT_TEST_OUT, OPT_TIRE, OPT_COUNT };
static const cli_option_t options[OPT_COUNT] = {
    [OPT_SAMPLES] = {"samples", true}, [OPT_TEST_SAMPLES] = {"test-samples", true},
    [OPT_SEED] = {"seed", true},       [OPT_NOISE] = {"noise", true},
    [OPT_OUT] = {"out", true},         [OPT_TEST_OUT] = {"test-out", true},
    [OPT_TIRE] = {"tire", true},
};
static const cli_program_t program = {"tire-datagen", help, options, OPT_COUNT, NULL, false};

typedef struct {
    size_t n_train;
    size_t n_test;
    uint64_t seed;
    double noise;
    const char *out;
    const char *test_out;
} datagen_options_t;

typedef struct {
    double x[7];
} state_t;

/* The manoeuvre classes and their shares of the runs. */
typedef enum {
    MAN_RAMP,            /* load and slip raised-cosine ramps over 30-150 ms, continuous */
    MAN_WOBBLE,          /* 0.5-4 Hz pitch-like load oscillation, continuous */
    MAN_BUS_STEPS,       /* 10 ms frames: a load ramp of 20-100 ms, a slip change of up to 0.3 within 100 ms */
    MAN_BUS_OSCILLATION, /* 10 ms frames: load oscillation of 1-20 Hz, up to +-1.5 kN */
    MAN_SPEED_RIPPLE,    /* 10 ms frames: wheel-speed ripple of 10-40 Hz, up to 3 % */
    MAN_TORQUE_RIPPLE,   /* 10 ms frames: rim spun by a drive torque with 10-40 Hz ripple (fallback) */
    MAN_COUNT
} manoeuvre_kind_t;

static const double kind_share[MAN_COUNT] = {0.2, 0.15, 0.25, 0.2, 0.1, 0.1};

typedef struct {
    manoeuvre_kind_t kind;
    double p_kpa;
    double v_mps;
    double load0;
    double load1;
    double slip0;
    double slip1;
    double amp;      /* wobble: fraction of load0; bus oscillation: N; ripples: fraction */
    double freq_hz;
    double ramp_s;   /* load change */
    double slip_ramp_s;
    double start_s;  /* bus steps: when the load starts to change; the slip change starts later */
} manoeuvre_t;

static double uniform(rng_t *r, double lo, double hi)
{
    return lo + ((hi - lo) * rng_uniform(r));
}

static manoeuvre_kind_t draw_kind(rng_t *r)
{
    double u = rng_uniform(r);
    for (int k = 0; k + 1 < MAN_COUNT; k++) {
        u -= kind_share[k];
        if (u < 0.0) {
            return (manoeuvre_kind_t)k;
        }
    }
    return (manoeuvre_kind_t)(MAN_COUNT - 1);
}

/* The rim's angular speed at ground speed v and slip s (s = 1 - v / (omega R)). */
static double rim_speed(double v, double slip)
{
    return v / ((1.0 - slip) * WHEEL_RADIUS_M);
}

/* The slip at which the rim turns at omega. */
static double slip_at(double v, double omega)
{
    return 1.0 - (v / (omega * WHEEL_RADIUS_M));
}

static void draw_manoeuvre(rng_t *r, manoeuvre_t *m)
{
    memset(m, 0, sizeof *m);
    m->kind = draw_kind(r);
    m->p_kpa = uniform(r, PRESSURE_MIN_KPA, PRESSURE_MAX_KPA);
    m->v_mps = uniform(r, 0.5, 4.0);
    m->load0 = uniform(r, 1000.0 * g_load_scale, 8000.0 * g_load_scale);
    m->load1 = uniform(r, 1000.0 * g_load_scale, 8000.0 * g_load_scale);
    m->slip0 = uniform(r, -0.3, 0.6);
    m->slip1 = uniform(r, -0.3, 0.6);
    m->start_s = uniform(r, 0.05, 0.2);
    /* Loads and slips change over 20-150 ms, as a vehicle's do: an
     * instantaneous kN step would fill the data with transients no vehicle
     * input produces. Load changes are slowed to LOAD_RATE_MAX and slip
     * changes to keep the rim's angular acceleration within WHEEL_ACCEL_MAX. */
    const double dw = fabs(rim_speed(m->v_mps, m->slip1) - rim_speed(m->v_mps, m->slip0));
    const double dload = fabs(m->load1 - m->load0);
    switch (m->kind) {
    case MAN_RAMP:
        /* a raised cosine over T peaks at pi/2 dload/T */
        m->ramp_s = fmax(uniform(r, 0.03, 0.15), 1.5707963267948966 * dload / LOAD_RATE_MAX);
        /* a raised cosine over T peaks at pi/2 dw/T */
        m->slip_ramp_s = fmax(m->ramp_s, 1.5707963267948966 * dw / WHEEL_ACCEL_MAX);
        break;
    case MAN_WOBBLE: {
        m->amp = uniform(r, 0.1, 0.4);
        m->freq_hz = uniform(r, 0.5, 4.0);
        /* the slip swing (1 - cos(pi f t)) / 2 peaks at dw (pi f)^2 / 2 */
        const double wf = 3.141592653589793 * m->freq_hz;
        const double dw_max = 2.0 * WHEEL_ACCEL_MAX / (wf * wf);
        if (dw > dw_max) {
            const double w0 = rim_speed(m->v_mps, m->slip0);
            const double w1 = rim_speed(m->v_mps, m->slip1);
            m->slip1 = slip_at(m->v_mps, w0 + ((w1 > w0) ? dw_max : -dw_max));
        }
        break;
    }
    case MAN_BUS_STEPS:
        /* The slip changes by at most 0.3 within 50-100 ms (an unbounded change
         * in two 10 ms frames stepped the rim by 10 rad/s and filled the data
         * with link rates no vehicle produces). */
        m->ramp_s = fmax(uniform(r, 0.02, 0.1), dload / LOAD_RATE_MAX);
        m->slip1 = fmin(0.6, fmax(-0.3, m->slip0 + uniform(r, -0.3, 0.3)));
        m->slip_ramp_s = fmax(uniform(r, 0.05, 0.1),
                              fabs(rim_speed(m->v_mps, m->slip1) - rim_speed(m->v_mps, m->slip0)) / WHEEL_ACCEL_MAX);
        break;
    case MAN_BUS_OSCILLATION:
        /* at most 60 % of the mean load (the wheel keeps its contact) and a
         * slope 2 pi f A within LOAD_RATE_MAX */
        m->freq_hz = uniform(r, 1.0, 20.0);
        m->amp = fmin(fmin(uniform(r, 200.0 * g_load_scale, 1500.0 * g_load_scale), 0.6 * m->load0), LOAD_RATE_MAX / (TWO_PI * m->freq_hz));
        break;
    case MAN_SPEED_RIPPLE:
        /* a relative ripple a at f accelerates the rim by a omega 2 pi f */
        m->freq_hz = uniform(r, 10.0, 40.0);
        m->amp = fmin(uniform(r, 0.005, 0.03),
                      WHEEL_ACCEL_MAX / (rim_speed(m->v_mps, m->slip0) * TWO_PI * m->freq_hz));
        break;
    case MAN_TORQUE_RIPPLE:
    default:
        m->amp = uniform(r, 0.05, 0.3);
        m->freq_hz = uniform(r, 10.0, 40.0);
        break;
    }
}

/* Raised cosine from 0 to 1 over [t0, t0 + len]. */
static double raised(double t, double t0, double len)
{
    const double u = fmin(1.0, fmax(0.0, (t - t0) / len));
    return 0.5 * (1.0 - cos(3.141592653589793 * u));
}

/* Load (N) and slip commanded at time t; the bus classes see t at the start
 * of its 10 ms frame. The torque-ripple class spins the rim by torque after
 * its first 0.1 s (the torque itself is set in record_run). */
static void command(const manoeuvre_t *m, double t, double *load, double *slip)
{
    const bool bus = (m->kind != MAN_RAMP) && (m->kind != MAN_WOBBLE);
    const double tf = bus ? (floor(t / FRAME_S) * FRAME_S) : t;
    *load = m->load0;
    *slip = m->slip0;
    switch (m->kind) {
    case MAN_RAMP:
        *load = m->load0 + ((m->load1 - m->load0) * raised(tf, 0.0, m->ramp_s));
        *slip = m->slip0 + ((m->slip1 - m->slip0) * raised(tf, 0.0, m->ramp_s));
        break;
    case MAN_WOBBLE:
        *load = m->load0 * (1.0 + (m->amp * sin(TWO_PI * m->freq_hz * tf)));
        *slip = m->slip0 + ((m->slip1 - m->slip0) * 0.5 * (1.0 - cos(TWO_PI * m->freq_hz * 0.5 * tf)));
        break;
    case MAN_BUS_STEPS: {
        const double wl = fmin(1.0, fmax(0.0, (tf - m->start_s) / m->ramp_s));
        const double slip_start = m->start_s + 0.15;
        const double ws = fmin(1.0, fmax(0.0, (tf - slip_start) / m->slip_ramp_s));
        *load = m->load0 + ((m->load1 - m->load0) * wl);
        *slip = m->slip0 + ((m->slip1 - m->slip0) * ws);
        break;
    }
    case MAN_BUS_OSCILLATION:
        *load = m->load0 + (m->amp * sin(TWO_PI * m->freq_hz * tf));
        break;
    case MAN_SPEED_RIPPLE:
    case MAN_TORQUE_RIPPLE:
    default:
        break;
    }
}

#define TORQUE_MODE_S 0.1 /* torque ripple: speed-driven until then */

/* The ring model on the sidewall on soil id, stepped by linearly implicit
 * Euler (theta = 1): the step the states of gen/'s data were recorded with,
 * so that the node's choice of step does not move the training data. */
static void sidewall_config(tire_config_t *cfg, unsigned soil)
{
    tire_config_default(cfg);
    cfg->soil = *tire_soil_preset((tire_soil_id_t)soil);
    cfg->wheel = g_tire.wheel;
    cfg->link = sidewall_link(&g_sidewall);
    cfg->step_theta_num = (uint8_t)(1U << TIRE_STEP_THETA_SHIFT);
}

/* One random manoeuvre on a random soil; appends STATES_PER_RUN link states to pool. */
static void record_run(rng_t *r, state_t *pool)
{
    tire_config_t cfg;
    sidewall_config(&cfg, (unsigned)rng_below(r, TIRE_SOIL_COUNT));
    cfg.tick_s = (tire_real_t)FINE_STEP_S;
    tire_model_t model;
    (void)tire_init(&model, &cfg);
    manoeuvre_t m;
    draw_manoeuvre(r, &m);
    double torque0 = 0.0;
    double ripple_nm = 0.0;
    size_t n = 0;
    for (unsigned k = 0; k < RUN_STEPS; k++) {
        const double t = k * FINE_STEP_S;
        const double tf = floor(t / FRAME_S) * FRAME_S;
        double load = 0.0;
        double slip = 0.0;
        command(&m, t, &load, &slip);
        tire_input_t in;
        tire_output_t out;
        (void)tire_input_from_slip(&model, (tire_real_t)m.v_mps, (tire_real_t)slip, (tire_real_t)load,
                                   (tire_real_t)m.p_kpa, &in);
        if (m.kind == MAN_SPEED_RIPPLE) {
            in.wheel_speed_radps *= (tire_real_t)(1.0 + (m.amp * sin(TWO_PI * m.freq_hz * tf)));
        } else if (m.kind == MAN_TORQUE_RIPPLE && t >= TORQUE_MODE_S) {
            /* the wheel-speed signal is lost: the rim turns under the drive torque */
            in.wheel_speed_radps = tire_nan();
            in.drive_torque_valid = true;
            in.drive_torque_nm = (tire_real_t)(torque0 + (ripple_nm * sin(TWO_PI * m.freq_hz * tf)));
        }
        (void)tire_step(&model, &in, &out);
        if (m.kind == MAN_TORQUE_RIPPLE && t < TORQUE_MODE_S) {
            torque0 = (double)out.wheel_torque_nm; /* what the soil resists with at the switch */
            /* the ripple accelerates rim and ring by at most WHEEL_ACCEL_MAX */
            ripple_nm = fmin(m.amp * fabs(torque0), WHEEL_ACCEL_MAX * WHEEL_INERTIA_KGM2);
        }
        if ((k % RECORD_EVERY) == 0U) {
            tire_link_state_t ls;
            (void)tire_link_state_now(&model, &ls);
            for (int i = 0; i < 3; i++) {
                pool[n].x[i] = (double)ls.q[i];
                pool[n].x[3 + i] = (double)ls.u[i];
            }
            pool[n].x[6] = m.p_kpa;
            n++;
        }
    }
}

/* Per manoeuvre, the states where each of the six link coordinates is
 * smallest and largest: the transients' peaks, a few milliseconds long, that
 * uniform draws rarely hit. */
#define PEAKS_PER_RUN 12U
#define SWEEP_SHARE 0.1
#define PEAK_SHARE 0.1
static void run_peaks(const state_t *run, state_t *peaks)
{
    for (int d = 0; d < 6; d++) {
        size_t lo = 0;
        size_t hi = 0;
        for (size_t i = 1; i < STATES_PER_RUN; i++) {
            lo = (run[i].x[d] < run[lo].x[d]) ? i : lo;
            hi = (run[i].x[d] > run[hi].x[d]) ? i : hi;
        }
        peaks[2 * d] = run[lo];
        peaks[(2 * d) + 1] = run[hi];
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
                    sidewall_config(&cfg, soil);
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

/* Where drawn states come from: a set of states and its share of the rows. */
typedef struct {
    const state_t *states;
    size_t count;
    double share;
    bool real_draw; /* the state by floor(u count) of a uniform real u, not rng_below: equally
                     * uniform, and the committed data (gen/, make gen-check) were drawn so */
} source_t;

/* n rows drawn from the sources (by their shares, the last takes the rest),
 * perturbed, with noisy sidewall outputs. */
static void draw(rng_t *r, const source_t *src, size_t sources, const double spread[7], size_t n, double noise,
                 double *rows)
{
    for (size_t i = 0; i < n; i++) {
        double u = rng_uniform(r);
        size_t k = 0;
        while (k + 1 < sources && (src[k].count == 0 || u >= src[k].share)) {
            u -= src[k].share;
            k++;
        }
        const size_t pick = src[k].real_draw ? (size_t)(rng_uniform(r) * (double)src[k].count)
                                             : (size_t)rng_below(r, src[k].count);
        const state_t *s = &src[k].states[pick];
        double *row = &rows[i * 10];
        for (int d = 0; d < 6; d++) {
            row[d] = s->x[d] + (0.1 * spread[d] * rng_normal(r));
        }
        row[6] = fmin(PRESSURE_MAX_KPA, fmax(PRESSURE_MIN_KPA, s->x[6] + (5.0 * rng_normal(r))));
        sidewall_forces(&g_sidewall, row, &row[7]);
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

/* Writes the rows into an opened output (PATH.tmp until renamed, or stdout). */
static bool write_csv(outfile_t *f, const double *rows, size_t n)
{
    fprintf(f->file, "dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm\n");
    for (size_t i = 0; i < n; i++) {
        const double *row = &rows[i * 10];
        fprintf(f->file, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", row[0], row[1], row[2], row[3],
                row[4], row[5], row[6], row[7], row[8], row[9]);
    }
    return outfile_sync(f);
}

/* Both files or neither: each is written and synced before either is renamed into place. */
static int write_both(const char *out, const char *test_out, const double *rows, size_t n_train, size_t n_test)
{
    outfile_t train_file;
    outfile_t test_file = {NULL, "", "", NULL, NULL, false};
    bool ok = outfile_open(&train_file, "tire-datagen", to_stdout(out) ? "-" : out, OUTFILE_REPLACE);
    ok = ok && (n_test == 0 || outfile_open(&test_file, "tire-datagen", test_out, OUTFILE_REPLACE));
    ok = ok && write_csv(&train_file, rows, n_train);
    ok = ok && (n_test == 0 || write_csv(&test_file, &rows[n_train * 10], n_test));
    ok = ok && outfile_commit(&train_file) && (n_test == 0 || outfile_commit(&test_file));
    if (!ok) {
        outfile_discard(&train_file);
        outfile_discard(&test_file);
    }
    return ok ? 0 : 1;
}

/* The pool's rig-sweep steady states, then the manoeuvres (training runs
 * first, each training run's peaks into peaks); returns the sweep states. */
static size_t record_pool(rng_t *r, size_t runs_train, size_t runs_test, state_t *pool, state_t *peaks)
{
    const size_t sweeps = record_sweeps(pool);
    for (size_t k = 0; k < runs_train + runs_test; k++) {
        state_t *run = &pool[sweeps + (k * STATES_PER_RUN)];
        record_run(r, run);
        if (k < runs_train) {
            run_peaks(run, &peaks[k * PEAKS_PER_RUN]);
        }
        if ((k + 1) % 100 == 0) {
            fprintf(stderr, "tire-datagen: %zu/%zu manoeuvres\n", k + 1, runs_train + runs_test);
        }
    }
    return sweeps;
}

/* Whether path (unless stdout) can be written through path.tmp and replaced. */
static bool replaceable(const char *path)
{
    return to_stdout(path) || outfile_check("tire-datagen", path, "checked before anything is written");
}

static void parse(int argc, char **argv, datagen_options_t *o)
{
    *o = (datagen_options_t){3000, 1000, 1, 0.01, NULL, NULL};
    tirefile_table1(&g_tire);
    const char *val = NULL;
    int first = 0;
    int k;
    while ((k = cli_next_option(&program, argc, argv, &val, &first)) != CLI_END) {
        char opt[32];
        snprintf(opt, sizeof opt, "--%s", options[k].name);
        switch (k) {
        case OPT_SAMPLES: o->n_train = (size_t)cli_option_whole(program.prog, opt, val, 10, 1e6); break;
        case OPT_TEST_SAMPLES: o->n_test = (size_t)cli_option_whole(program.prog, opt, val, 0, 1e6); break;
        case OPT_SEED: o->seed = (uint64_t)cli_option_whole(program.prog, opt, val, 0, 9007199254740992.0); break;
        case OPT_NOISE: o->noise = cli_option_number(program.prog, opt, val, 0, 1); break;
        case OPT_OUT: o->out = val; break;
        case OPT_TIRE:
            if (!tirefile_read(program.prog, val, &g_tire)) {
                exit(EXIT_USAGE);
            }
            break;
        default: o->test_out = val; break;
        }
    }
    cli_no_operands(&program, argc, argv, first);
    sidewall_tyre_of(&g_tire.link, (double)g_tire.rated_pressure_kpa, (double)g_tire.wheel.radius_m, &g_sidewall);
    g_load_scale = (double)g_tire.rated_load_n / 4400.0; /* Table 1's rated load (tires/table1.tire) */
}

/* Exit status 2 (a usage error), 1 (an output that cannot be written) or 0
 * for the two destinations, checked before anything is written. */
static int check_destinations(datagen_options_t *o)
{
    const char *out = o->out;
    const char *test_out = o->test_out;
    if (o->n_test > 0 && test_out == NULL) {
        if (out == NULL || strcmp(out, "-") == 0) {
            o->n_test = 0; /* stdout carries the training rows only */
        } else {
            fprintf(stderr, "tire-datagen: --test-samples needs --test-out FILE (or --test-samples 0)\n");
            return EXIT_USAGE;
        }
    }
    /* One destination for both sets would hold the test rows only (or two CSVs in one). */
    if (o->n_test > 0 && (to_stdout(out) ? to_stdout(test_out) : (strcmp(out, test_out) == 0))) {
        fprintf(stderr, "tire-datagen: --out and --test-out must be different files, both are '%s'\n",
                to_stdout(out) ? "-" : out);
        return EXIT_USAGE;
    }
    if (o->n_test > 0 && !to_stdout(out) && !to_stdout(test_out)) {
        char out_tmp[4096];
        char test_tmp[4096];
        snprintf(out_tmp, sizeof out_tmp, "%s.tmp", out);
        snprintf(test_tmp, sizeof test_tmp, "%s.tmp", test_out);
        if (outfile_same(out, test_out)) {
            fprintf(stderr, "tire-datagen: --out and --test-out must be different files, '%s' and '%s' are one file\n",
                    out, test_out);
            return EXIT_USAGE;
        }
        if (outfile_same(out_tmp, test_out) || outfile_same(test_tmp, out)) {
            fprintf(stderr, "tire-datagen: --out and --test-out must not be each other's temporary FILE.tmp ('%s', '%s')\n",
                    out, test_out);
            return EXIT_USAGE;
        }
    }
    /* Both files or neither: every target is checked before a row is written
     * (a directory in the way of --test-out used to be found only after the
     * training file had been replaced). */
    if (!replaceable(out) || (o->n_test > 0 && !replaceable(test_out))) {
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    datagen_options_t opt;
    parse(argc, argv, &opt);
    const int checked = check_destinations(&opt);
    if (checked != 0) {
        return checked;
    }
    const size_t n_train = opt.n_train;
    const size_t n_test = opt.n_test;
    const char *out = opt.out;
    const char *test_out = opt.test_out;
    /* Manoeuvres: enough that each drawn state is rarely drawn twice. */
    const size_t runs_train = 60 + (n_train / 10);
    const size_t runs_test = (n_test > 0) ? (20 + (n_test / 25)) : 0;
    /* pool: [rig-sweep steady states][training manoeuvres][test manoeuvres] */
    state_t *pool = malloc((SWEEP_STATES + ((runs_train + runs_test) * STATES_PER_RUN)) * sizeof *pool);
    state_t *peaks = malloc(runs_train * PEAKS_PER_RUN * sizeof *peaks);
    double *rows = malloc((n_train + n_test) * 10 * sizeof *rows);
    if (pool == NULL || peaks == NULL || rows == NULL) {
        fprintf(stderr, "tire-datagen: out of memory\n");
        return 1;
    }
    rng_t r;
    rng_seed(&r, opt.seed);
    const size_t sweeps = record_pool(&r, runs_train, runs_test, pool, peaks);
    const size_t pool_train = sweeps + (runs_train * STATES_PER_RUN);
    double spread[7];
    pool_spread(&pool[sweeps], pool_train - sweeps, spread); /* the manoeuvres' spread of states */
    /* Training rows: a tenth around the sweep states, a tenth around the
     * manoeuvres' peaks (so the envelope reaches as far as they went), the
     * rest anywhere in the manoeuvres. Test rows: anywhere in theirs. */
    const source_t train_src[3] = {{pool, sweeps, SWEEP_SHARE, false},
                                   {peaks, runs_train * PEAKS_PER_RUN, PEAK_SHARE, false},
                                   {&pool[sweeps], pool_train - sweeps, 1.0, true}};
    draw(&r, train_src, 3, spread, n_train, opt.noise, rows);
    if (n_test > 0) {
        const source_t test_src = {&pool[pool_train], runs_test * STATES_PER_RUN, 1.0, false};
        draw(&r, &test_src, 1, spread, n_test, opt.noise, &rows[n_train * 10]);
    }
    const int rc = write_both(out, test_out, rows, n_train, n_test);
    if (rc == 0) {
        fprintf(stderr, "tire-datagen: %zu training rows from %zu manoeuvres, %zu test rows from %zu others, seed %llu\n",
                n_train, runs_train, n_test, runs_test, (unsigned long long)opt.seed);
    }
    free(pool);
    free(peaks);
    free(rows);
    return cli_close_stdout("tire-datagen", rc);
}

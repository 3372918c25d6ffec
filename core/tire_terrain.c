/*
 * tire_terrain.c - contact arc, stresses and their quadrature (DESIGN.md 2).
 */
#include "tire_terrain.h"

#include "tire_math.h"

/* Gauss-Legendre, 8 nodes on [-1, 1]: the positive half (nodes are symmetric). */
#define TIRE_GL_HALF 4U

/* Below this width (rad) a sub-arc carries no measurable force and is skipped:
 * it also guards the division by theta_m - theta_2. */
#define TIRE_ARC_MIN_RAD TIRE_R(1.0e-6)

/* cppcheck-suppress misra-c2012-8.7 ; deviation D2: external for tests/test_terrain.c */
void tire_contact_setup(const tire_wheel_t *wheel, const tire_soil_t *soil, tire_real_t sinkage_m,
                        tire_real_t slip, tire_contact_t *contact)
{
    const tire_real_t r = wheel->radius_m;
    const tire_real_t h = tire_clamp(sinkage_m, TIRE_R(0.0), r);
    contact->radius_m = r;
    contact->width_m = wheel->width_m;
    contact->theta1_rad = tire_acos(TIRE_R(1.0) - (h / r));
    contact->theta2_rad = -tire_acos(TIRE_R(1.0) - ((soil->rebound_ratio * h) / r));
    contact->thetam_rad = tire_clamp((soil->c1 + (soil->c2 * slip)) * contact->theta1_rad,
                                     contact->theta2_rad, contact->theta1_rad);
    tire_sincos(contact->theta1_rad, &contact->sin_theta1, &contact->cos_theta1);
    contact->exponent_n = soil->exponent_n;
    contact->stress_scale =
        ((soil->k_c / wheel->width_m) + soil->k_phi) * tire_pow(r, soil->exponent_n);
    contact->cohesion_pa = soil->cohesion_pa;
    tire_real_t sin_phi = TIRE_R(0.0);
    tire_real_t cos_phi = TIRE_R(1.0);
    tire_sincos(soil->friction_rad, &sin_phi, &cos_phi);
    contact->tan_phi = sin_phi / cos_phi;
    contact->inv_shear_modulus = TIRE_R(1.0) / soil->shear_modulus_m;
    contact->slip = slip;
}

/* x^n for x in [0, 1] and n > 0: tire_pow(x, n) written as e^-t with
 * t = -n log x >= 0 (the same value in double, the shorter e^-t in float). */
static tire_real_t pow_unit(tire_real_t x, tire_real_t n)
{
    return (x > TIRE_R(0.0)) ? tire_exp_neg(-(n * tire_log(x))) : TIRE_R(0.0);
}

/* The normal stress at theta, given cos theta. */
static tire_real_t normal_stress(const tire_contact_t *contact, tire_real_t theta_rad, tire_real_t cos_theta)
{
    const tire_real_t t1 = contact->theta1_rad;
    const tire_real_t t2 = contact->theta2_rad;
    const tire_real_t tm = contact->thetam_rad;
    /* The rear arc maps linearly onto the front one (Wong-Reece); on the front
     * arc the angle is its own equivalent and its cosine is known. */
    tire_real_t cos_equivalent = cos_theta;
    if ((theta_rad < tm) && ((tm - t2) > TIRE_ARC_MIN_RAD)) {
        cos_equivalent = tire_cos(t1 - (((theta_rad - t2) * (t1 - tm)) / (tm - t2)));
    }
    /* cos equivalent - cos theta_1 <= 1 - cos theta_1 <= 1 (theta_1 in [0, pi/2]) */
    const tire_real_t base = tire_fmax(cos_equivalent - contact->cos_theta1, TIRE_R(0.0));
    return contact->stress_scale * pow_unit(base, contact->exponent_n);
}

/* The stresses at theta, given sin theta and the normal stress there. */
static void stress_at(const tire_contact_t *contact, tire_real_t theta_rad, tire_real_t sin_theta,
                      tire_real_t sigma, tire_stress_t *stress)
{
    const tire_real_t r = contact->radius_m;
    const tire_real_t arc = contact->sin_theta1 - sin_theta;
    const tire_real_t j = r * ((contact->theta1_rad - theta_rad) - ((TIRE_R(1.0) - contact->slip) * arc));
    /* e^(-|j| / K); -(|j| / K) is exactly -|j| / K */
    const tire_real_t decay = tire_exp_neg(tire_fabs(j) * contact->inv_shear_modulus);
    const tire_real_t tau_max = contact->cohesion_pa + (sigma * contact->tan_phi);
    const tire_real_t mobilised = TIRE_R(1.0) - decay;
    stress->sigma_pa = sigma;
    const tire_real_t tau = tau_max * mobilised;
    stress->tau_pa = (j < TIRE_R(0.0)) ? -tau : tau;
    /* d tau / d j = tau_max e^(-|j|/K) / K for either sign of j; d j / d s = R arc. */
    stress->dtau_dslip_pa = tau_max * decay * contact->inv_shear_modulus * r * arc;
}

/* External for tests/test_terrain.c (D2); the core itself uses stress_at. */
void tire_contact_stress(const tire_contact_t *contact, tire_real_t theta_rad, tire_stress_t *stress)
{
    tire_real_t s = TIRE_R(0.0);
    tire_real_t c = TIRE_R(0.0);
    tire_sincos(theta_rad, &s, &c);
    stress_at(contact, theta_rad, s, normal_stress(contact, theta_rad, c), stress);
}

/* Integrates over the sub-arc between `end` (where the stress vanishes like
 * (theta - end)^n) and theta_m. theta = end + (theta_m - end) u^2 removes the
 * root singularity, so 8 Gauss nodes reach 0.1 % (tests/test_terrain.c).
 * sigma[] holds the normal stress of each node: computed and stored, or, with
 * reuse_sigma, taken from the front arc's node of the same u (below).
 * Returns whether the arc was wide enough to integrate. */
static bool integrate_arc(const tire_contact_t *contact, tire_real_t end, tire_real_t sigma[2U * TIRE_GL_HALF],
                          bool reuse_sigma, tire_terrain_forces_t *sum)
{
    static const tire_real_t gl_node[TIRE_GL_HALF] = {
        TIRE_R(0.1834346424956498), TIRE_R(0.5255324099163290),
        TIRE_R(0.7966664774136267), TIRE_R(0.9602898564975363)};
    static const tire_real_t gl_weight[TIRE_GL_HALF] = {
        TIRE_R(0.3626837833783620), TIRE_R(0.3137066458778873),
        TIRE_R(0.2223810344533745), TIRE_R(0.1012285362903763)};
    const tire_real_t span = contact->thetam_rad - end;
    const bool wide = (span > TIRE_ARC_MIN_RAD) || (span < -TIRE_ARC_MIN_RAD); /* |span| > min */
    if (wide) {
        /* the sums as locals (registers), the same additions in the same order */
        tire_real_t fx = sum->fx_n;
        tire_real_t fz = sum->fz_n;
        tire_real_t moment = sum->moment_nm;
        tire_real_t resistance = sum->resistance_n;
        tire_real_t dfx = sum->dfx_dslip_n;
        tire_real_t dfz = sum->dfz_dslip_n;
        tire_real_t dmoment = sum->dmoment_dslip_nm;
        for (uint32_t i = 0U; i < TIRE_GL_HALF; i++) {
            for (uint32_t side = 0U; side < 2U; side++) {
                const uint32_t node = (2U * i) + side;
                const tire_real_t x = (side == 0U) ? gl_node[i] : -gl_node[i];
                const tire_real_t u = TIRE_R(0.5) * (TIRE_R(1.0) + x); /* [0, 1] */
                /* d theta = 2 span u du, du = dx / 2 */
                const tire_real_t wv = gl_weight[i] * span * u;
                const tire_real_t w = (wv < TIRE_R(0.0)) ? -wv : wv;
                const tire_real_t theta = end + (span * u * u);
                tire_real_t s = TIRE_R(0.0);
                tire_real_t c = TIRE_R(0.0);
                tire_sincos(theta, &s, &c);
                if (!reuse_sigma) {
                    sigma[node] = normal_stress(contact, theta, c);
                }
                tire_stress_t st;
                stress_at(contact, theta, s, sigma[node], &st);
                fx += w * ((st.tau_pa * c) - (st.sigma_pa * s));
                fz += w * ((st.sigma_pa * c) + (st.tau_pa * s));
                moment += w * st.tau_pa;
                resistance += w * (st.sigma_pa * s);
                dfx += w * (st.dtau_dslip_pa * c);
                dfz += w * (st.dtau_dslip_pa * s);
                dmoment += w * st.dtau_dslip_pa;
            }
        }
        sum->fx_n = fx;
        sum->fz_n = fz;
        sum->moment_nm = moment;
        sum->resistance_n = resistance;
        sum->dfx_dslip_n = dfx;
        sum->dfz_dslip_n = dfz;
        sum->dmoment_dslip_nm = dmoment;
    }
    return wide;
}

void tire_terrain_forces(const tire_wheel_t *wheel, const tire_soil_t *soil, tire_real_t sinkage_m,
                         tire_real_t slip, tire_terrain_forces_t *forces)
{
    forces->fx_n = TIRE_R(0.0);
    forces->fz_n = TIRE_R(0.0);
    forces->moment_nm = TIRE_R(0.0);
    forces->resistance_n = TIRE_R(0.0);
    forces->dfx_dslip_n = TIRE_R(0.0);
    forces->dfz_dslip_n = TIRE_R(0.0);
    forces->dmoment_dslip_nm = TIRE_R(0.0);
    if (sinkage_m > TIRE_R(0.0)) {
        tire_contact_t contact;
        tire_contact_setup(wheel, soil, sinkage_m, slip, &contact);
        tire_real_t sigma[2U * TIRE_GL_HALF];
        const bool front = integrate_arc(&contact, contact.theta1_rad, sigma, false, forces);
        /* The rear node of parameter u maps (Wong-Reece) to the equivalent
         * angle theta_1 - (theta_1 - theta_m) u^2, which is the front node of
         * the same u: the same normal stress. The float build takes it from
         * the front arc (saving a cos, log and exp per rear node; the mapped
         * angle differs by rounding only); the double reference computes it
         * through the mapping, as it always has. */
#if TIRE_REAL_DOUBLE
        const bool reuse = false;
        (void)front;
#else
        const bool reuse = front;
#endif
        (void)integrate_arc(&contact, contact.theta2_rad, sigma, reuse, forces);
        /* F = R b int(stress) d theta; M_g = R^2 b int(tau) d theta (paper eq. 3). */
        const tire_real_t rb = wheel->radius_m * wheel->width_m;
        forces->fx_n *= rb;
        forces->fz_n *= rb;
        forces->resistance_n *= rb;
        forces->dfx_dslip_n *= rb;
        forces->dfz_dslip_n *= rb;
        forces->moment_nm *= rb * wheel->radius_m;
        forces->dmoment_dslip_nm *= rb * wheel->radius_m;
    }
}

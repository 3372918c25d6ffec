/* SPDX-License-Identifier: MIT */
/*
 * tire_soil_presets.h - the preset soil sets, written once, as the float
 * presets (tire_soil.c) and their fixed-point twins (tire_soil_q.c) read
 * them. Header-only; internal to the core.
 *
 * Values: Wong, Theory of Ground Vehicles, Table 2.3; k_c in N/m^(n+1),
 * k_phi in N/m^(n+2). Columns: n, k_c, k_phi, c (Pa), phi (deg), K (m), c1,
 * c2 (Wong-Reece's maximum-stress angle), in tire_soil_id_t order. Each row
 * is expanded by the caller's X(n, k_c, k_phi, c, phi_deg, K, c1, c2).
 */
#ifndef TIRE_SOIL_PRESETS_H
#define TIRE_SOIL_PRESETS_H

/* cppcheck-suppress misra-c2012-20.7 ; deviation D9: X names the macro each row expands, which parentheses would not call */
#define TIRE_SOIL_PRESETS(X)                                     \
    X(0.793, 102e3, 5301e3, 1.3e3, 31.1, 0.012, 0.43, 0.32)     \
    X(1.1, 0.99e3, 1528.43e3, 1.04e3, 28.0, 0.025, 0.18, 0.32)  \
    X(0.7, 5.27e3, 1515.04e3, 1.72e3, 29.0, 0.025, 0.43, 0.32)  \
    X(0.5, 13.19e3, 692.15e3, 4.14e3, 13.0, 0.006, 0.43, 0.32)  \
    X(0.73, 41.6e3, 2471e3, 6.1e3, 26.6, 0.025, 0.43, 0.32)

/* Every preset's rebound ratio: the soil springs back by none of its
 * sinkage. */
#define TIRE_SOIL_PRESET_REBOUND 0.0

/* Normal damping of the ring on the soil: about 0.8 of critical for the whole
 * wheel (12.8 kg) bouncing on the soil's tangent stiffness at nominal load
 * (~2.5e5 N/m, LETE, 4.4 kN). Not in the paper; zero effect at steady state. */
#define TIRE_SOIL_PRESET_DAMPING_NS_PER_M 3000.0

/* Radians per degree. */
#define TIRE_SOIL_PRESET_RAD_PER_DEG 0.017453292519943295

/* tan x for a constant |x| <= pi/3, as a constant expression (the fixed-point
 * presets are folded by the compiler, with no floating point at run time):
 * the sine and cosine series to x^23 and x^22 in Horner form, whose
 * truncation is below 1e-20 there. */
#define TIRE_SIN_CONST_(x2) \
    (1.0 - (x2) / 6.0 * (1.0 - (x2) / 20.0 * (1.0 - (x2) / 42.0 * (1.0 - (x2) / 72.0 * \
    (1.0 - (x2) / 110.0 * (1.0 - (x2) / 156.0 * (1.0 - (x2) / 210.0 * (1.0 - (x2) / 272.0 * \
    (1.0 - (x2) / 342.0 * (1.0 - (x2) / 420.0 * (1.0 - (x2) / 506.0)))))))))))
#define TIRE_COS_CONST_(x2) \
    (1.0 - (x2) / 2.0 * (1.0 - (x2) / 12.0 * (1.0 - (x2) / 30.0 * (1.0 - (x2) / 56.0 * \
    (1.0 - (x2) / 90.0 * (1.0 - (x2) / 132.0 * (1.0 - (x2) / 182.0 * (1.0 - (x2) / 240.0 * \
    (1.0 - (x2) / 306.0 * (1.0 - (x2) / 380.0 * (1.0 - (x2) / 462.0)))))))))))
#define TIRE_TAN_CONST(x) ((x) * TIRE_SIN_CONST_((x) * (x)) / TIRE_COS_CONST_((x) * (x)))

#endif /* TIRE_SOIL_PRESETS_H */

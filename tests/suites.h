/* SPDX-License-Identifier: MIT */
/* Test suites; tests/main.c runs them in this order on host and target. */
#ifndef TESTS_SUITES_H
#define TESTS_SUITES_H

void suite_math(void);
void suite_terrain(void);
void suite_model(void);
void suite_contact(void);
void suite_soil_id(void);
void suite_lssvm(void);
void suite_can(void);
void suite_fixed(void);
void suite_terrain_q(void);
void suite_model_q(void);
void suite_node(void);
void suite_node_q(void);

#endif

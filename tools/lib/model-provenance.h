/* SPDX-License-Identifier: MIT */
/*
 * model-provenance.h - where the trained map the program links came from:
 * the provenance lines of gen/tire_lssvm_model.c's header (the trainer, its
 * settings, the data and the CV MSE), extracted by the Makefile at build
 * time, so --version names the model actually linked. One line per entry,
 * each ending in a newline.
 */
#ifndef MODEL_PROVENANCE_H
#define MODEL_PROVENANCE_H

extern const char model_provenance[];

#endif /* MODEL_PROVENANCE_H */

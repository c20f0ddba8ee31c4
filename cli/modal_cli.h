/* Options shared by `modes` and `sweep`: model, resolution, count, position. */
#ifndef LIFTVIB_MODAL_CLI_H
#define LIFTVIB_MODAL_CLI_H

#include <stdbool.h>

#include "cli.h"

typedef struct {
  lv_modal_model model;
  bool model_set;
  long elements;     /* -1: default of the model */
  long count;        /* -1: default */
  double fmax_hz;    /* 0: unused */
  double car_rope, counterweight_rope; /* NaN when not given */
} modal_cli_args;

void modal_cli_args_init(modal_cli_args *a);
/* Handles the option letters c (car rope), w (counterweight rope), m, n, k, f. */
bool modal_cli_option(const char *cmd, int c, const char *arg, modal_cli_args *a);
/* Options for one model, with its default resolution when none was given. */
lv_modal_options modal_cli_options(const modal_cli_args *a, lv_modal_model model);
/* The position from --car-rope / --counterweight-rope (exactly one) and its network. */
int modal_cli_position(const char *cmd, const lv_installation *inst, const modal_cli_args *a,
                       lv_position *pos, lv_network *net);
/* Mode shapes 2-5 plot: DPM with the discrete model `cmp` overlaid. */
int modal_cli_shape_plot(const char *cmd, const lv_installation *inst, const lv_network *net,
                         const lv_position *pos, const modal_cli_args *a, lv_modal_model cmp,
                         const char *path);

#endif

/* Internal interfaces between the modal solvers and lv_modal_solve. */
#ifndef LIFTVIB_MODAL_INTERNAL_H
#define LIFTVIB_MODAL_INTERNAL_H

#include "liftvib/modal.h"

/* Allocates out's arrays; points_per_span NULL means no span shape tables. */
lv_status lv_modes_alloc(lv_modes *m, const lv_network *net, size_t n_modes, bool dpm,
                         const size_t *points_per_span, lv_error *err);

lv_status lv_dpm_solve(const lv_network *net, const lv_modal_options *opt, lv_modes *out,
                       lv_error *err);
lv_status lv_discrete_solve(const lv_network *net, const lv_modal_options *opt, lv_modes *out,
                            lv_error *err);

/* Sign convention shared by all models: the coordinate with the largest share
 * of the modal mass moves positively. Flips the mode in place if needed and
 * returns the factor applied (+1 or -1). */
double lv_modal_sign_factor(const lv_network *net, const double *coord_shape);

#endif

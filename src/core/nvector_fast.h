/* Optimised element-wise kernels for SUNDIALS serial vectors (why:
 * nvector_fast.c). Internal to the library. */
#ifndef LV_CORE_NVECTOR_FAST_H
#define LV_CORE_NVECTOR_FAST_H

#include <sundials/sundials_nvector.h>

/* Replaces the element-wise operations in v's ops table (NVECTOR_SERIAL
 * only; other vectors are left alone). Call it on a vector before any
 * integrator clones it. */
void lv_nvec_use_fast_kernels(N_Vector v);

#endif

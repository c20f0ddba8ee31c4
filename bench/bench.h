/* Benchmarks: each prints its figures; `liftvib_bench [NAME...]` runs some or all. */
#ifndef LIFTVIB_BENCH_H
#define LIFTVIB_BENCH_H

#include <stddef.h>

#include "liftvib/network.h"

/* Monotonic wall-clock seconds. */
double bench_now(void);
/* CPU seconds of this process (one core when single-threaded). */
double bench_cpu(void);

/* Baseline for the DPM: sign changes of the pole-free characteristic function
 * on a uniform grid of step df (Hz) up to fmax: no completeness guarantee and no
 * accuracy beyond the grid. */
size_t bench_sign_change_scan(const lv_network *net, double fmax, double df);

void bench_modal(void);
void bench_report(void);
void bench_modal_2to1(void);
void bench_drive(void);
void bench_io(void);
void bench_signal(void);
void bench_travel_lpm(void);
void bench_travel_network(void);
void bench_identify(void);
void bench_galerkin(void);
void bench_galerkin_table(void);
void bench_study(void);

#endif

/* Benchmarks: each prints its figures; `liftvib_bench [NAME...]` runs some or all. */
#ifndef LIFTVIB_BENCH_H
#define LIFTVIB_BENCH_H

/* Monotonic wall-clock seconds. */
double bench_now(void);
/* CPU seconds of this process (one core when single-threaded). */
double bench_cpu(void);

void bench_modal(void);
void bench_report(void);
void bench_modal_2to1(void);
void bench_drive(void);
void bench_io(void);
void bench_signal(void);
void bench_travel_lpm(void);
void bench_identify(void);
void bench_galerkin(void);

#endif

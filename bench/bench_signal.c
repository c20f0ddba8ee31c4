/* Benchmark of the signal module on the reference thesis's workload: a 15 s
 * acceleration record sampled at 16384 Hz, its Burg spectrogram over 0-128 Hz
 * (blocks of 200 samples, 90 % overlap, AR order 150, after decimation) and
 * its Welch PSD; each timed against the same computation in GNU Octave
 * (decimate + a loop of pburg; pwelch) when octave is installed. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "liftvib/signal.h"

void bench_signal(void);

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* tones of a drive (shaft, electrical harmonics, a resonance sweep) in noise */
static double *make_signal(size_t n, double fs) {
  double *x = malloc(n * sizeof *x);
  uint64_t s = 88172645463325252ULL;
  for (size_t i = 0; i < n; i++) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    double u = (double)(s >> 11) / 9007199254740992.0 - 0.5, t = (double)i / fs;
    x[i] = 0.3 * sin(2.0 * 3.141592653589793 * 6.1 * t) + 0.5 * sin(2.0 * 3.141592653589793 * 48.8 * t) +
           0.2 * sin(2.0 * 3.141592653589793 * (20.0 + 4.0 * t) * t) + 0.2 * u;
  }
  return x;
}

/* Octave's times (s): decimate, pburg loop, pwelch; returns 0 on success. */
static int octave_times(const double *x, size_t n, double *td, double *tl, double *tw) {
  if (system("octave --no-gui --quiet --norc --eval \"pkg load signal\" >/dev/null 2>&1") != 0)
    return -1;
  char dat[] = "/tmp/liftvib_bench_signal_XXXXXX";
  int fd = mkstemp(dat);
  if (fd < 0) return -1;
  FILE *fp = fdopen(fd, "wb");
  fwrite(x, sizeof *x, n, fp);
  fclose(fp);
  char res[sizeof dat + 8], cmd[4096];
  snprintf(res, sizeof res, "%s.res", dat);
  snprintf(cmd, sizeof cmd,
           "octave --no-gui --quiet --norc --eval \"pkg load signal; "
           "f = fopen('%s', 'r'); x = fread(f, Inf, 'double'); fclose(f); "
           "td = Inf; tl = Inf; tw = Inf; "
           "for r = 1:3, tic; xd = decimate(x, 32); td = min(td, toc); "
           "tic; nt = floor((numel(xd) - 200) / 20) + 1; S = zeros(257, nt); "
           "for i = 1:nt, b = xd((i-1)*20 + (1:200)); b = b - mean(b); "
           "q = pburg(b, 150, 512, 512); S(:, i) = q(1:257); end; tl = min(tl, toc); "
           "tic; p = pwelch(x, hann(16384), 0.5, 16384, 16384, 'onesided', 'mean'); "
           "tw = min(tw, toc); end; "
           "f = fopen('%s', 'w'); fprintf(f, '%%.6g %%.6g %%.6g', td, tl, tw); fclose(f);\" "
           ">/dev/null 2>&1",
           dat, res);
  int rc = system(cmd);
  remove(dat);
  fp = fopen(res, "r");
  int ok = rc == 0 && fp && fscanf(fp, "%lf %lf %lf", td, tl, tw) == 3;
  if (fp) fclose(fp);
  remove(res);
  return ok ? 0 : -1;
}

void bench_signal(void) {
  double fs = 16384.0;
  size_t n = (size_t)(15.0 * fs);
  double *x = make_signal(n, fs);
  const int reps = 5;
  double t_spec = INFINITY, t_dec = INFINITY, t_welch = INFINITY, t_welch_exec = INFINITY;
  lv_signal_spectrogram s = {0};
  for (int r = 0; r < reps; r++) {
    double t0 = now();
    lv_signal_spectrogram_free(&s);
    if (lv_signal_spectrogram_burg(x, n, fs, 200, 0.9, 150, 128.0, &s, NULL) != LV_OK) {
      printf("signal: spectrogram failed\n");
      free(x);
      return;
    }
    t_spec = fmin(t_spec, now() - t0);
    double *y;
    size_t ny;
    t0 = now();
    lv_signal_decimate(x, n, 32, &y, &ny, NULL);
    t_dec = fmin(t_dec, now() - t0);
    free(y);
    lv_signal_welch_opts o;
    lv_signal_welch_opts_default(&o);
    o.segment = 16384;
    t0 = now();
    lv_signal_welch_plan *plan;
    lv_signal_welch_plan_create(&o, &plan, NULL);
    double *psd = malloc(lv_signal_welch_plan_nfreq(plan) * sizeof *psd);
    double t1 = now();
    lv_signal_welch_execute(plan, x, n, fs, psd, NULL, NULL);
    double t2 = now();
    t_welch = fmin(t_welch, t2 - t0);
    t_welch_exec = fmin(t_welch_exec, t2 - t1);
    free(psd);
    lv_signal_welch_plan_free(plan);
  }
  printf("signal: 15 s at 16384 Hz (%zu samples), best of %d runs\n", n, reps);
  printf("  Burg spectrogram 0-128 Hz (decimation %d to %g Hz, %zu blocks of 200, 90 %% overlap, "
         "order 150, %zu bins): %.2f ms, of which decimation %.2f ms and blocks %.2f ms\n",
         s.decimation, s.fs_analysis, s.nt, s.nf, 1e3 * t_spec, 1e3 * t_dec,
         1e3 * (t_spec - t_dec));
  printf("  Welch PSD (segment 16384, Hann, 50 %% overlap, mean removed): %.2f ms "
         "(%.2f ms execution, plan reusable)\n",
         1e3 * t_welch, 1e3 * t_welch_exec);
  double td, tl, tw;
  if (octave_times(x, n, &td, &tl, &tw) == 0) {
    printf("  Octave: decimate %.1f ms, pburg loop %.1f ms, pwelch %.1f ms\n", 1e3 * td, 1e3 * tl,
           1e3 * tw);
    printf("  speed-up vs Octave: Burg spectrogram blocks %.0fx, whole spectrogram incl. "
           "decimation %.0fx (target >= 20x); Welch %.1fx (target >= 1x)\n",
           tl / (t_spec - t_dec), (td + tl) / t_spec, tw / t_welch);
  } else {
    printf("  Octave with the signal package not available: no ratios\n");
  }
  lv_signal_spectrogram_free(&s);
  free(x);
}

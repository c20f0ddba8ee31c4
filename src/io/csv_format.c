/* Fast "%.<digits>g" formatting of doubles for the CSV writer.
 *
 * snprintf formats roughly 3-5 million doubles per second, which makes a 15-column, 16384 Hz,
 * 15 s simulation output take about a second. For up to 15 significant digits the decimal
 * significand fits a double exactly, so we scale by a power of ten that is itself exact
 * (10^0..10^22) and recover the exact rounding error of that one operation with fma: the
 * product residual x*s - RN(x*s), or the division residual x - RN(x/s)*s, is exactly
 * representable. Knowing the rounded quotient and the sign of the residual is enough to round
 * the exact value half-to-even, which is what glibc's printf does, so the digits are identical
 * to snprintf's. Values needing another scale (very large or small magnitudes) and 16-17 digits
 * go to snprintf. tests/test_csv.c compares both on millions of values. */
#include "liftvib/csv.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const double k_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
static const uint64_t k_ipow10[17] = {1ull,
                                      10ull,
                                      100ull,
                                      1000ull,
                                      10000ull,
                                      100000ull,
                                      1000000ull,
                                      10000000ull,
                                      100000000ull,
                                      1000000000ull,
                                      10000000000ull,
                                      100000000000ull,
                                      1000000000000ull,
                                      10000000000000ull,
                                      100000000000000ull,
                                      1000000000000000ull,
                                      10000000000000000ull};

static int format_slow(char *buf, double x, int digits) {
  return snprintf(buf, 32, "%.*g", digits, x);
}

/* Decimal significand n (digits digits) and exponent e with |x| ~ n * 10^(e - digits + 1),
 * correctly rounded half-to-even. Returns 0 when the fast path does not apply. */
/* floor(log10(ax)) or one less, from the binary exponent b of
 * ax = f 2^b, f in [0.5, 1) (log10(ax) lies in [(b - 1) log10 2, b log10 2)),
 * without a call to log10: decompose corrects it by one step when it is
 * one too small. */
static int decade_guess(double ax) {
  uint64_t bits;
  memcpy(&bits, &ax, sizeof bits);
  int b = (int)((bits >> 52) & 0x7ff) - 1022; /* ax = f 2^b, f in [0.5, 1) */
  if (b == -1022) frexp(ax, &b);              /* subnormal */
  const double x = (double)(b - 1) * 0.30102999566398120;
  const int t = (int)x; /* floor, without libm's */
  return t > x ? t - 1 : t;
}

static int decompose(double ax, int digits, uint64_t *n_out, int *e_out) {
  int e = decade_guess(ax);
  for (int iter = 0; iter < 4; iter++) {
    int k = digits - 1 - e;
    if (k > 22 || k < -22) return 0;
    double q, r;
    if (k >= 0) {
      double s = k_pow10[k];
      q = ax * s;
      r = fma(ax, s, -q); /* exact: ax*s - q */
    } else {
      double s = k_pow10[-k];
      q = ax / s;
      r = fma(-q, s, ax); /* exact: ax - q*s, same sign as the quotient's error */
    }
    if (q < (double)k_ipow10[digits - 1]) { /* RN is monotone: the exact value is below too */
      e--;
      continue;
    }
    double n = (double)(uint64_t)q; /* floor: 0 < q < 2^53 */
    double frac = q - n;            /* exact */
    /* |residual| <= ulp(q)/2 while frac is a multiple of ulp(q): only frac == 0.5 needs r. */
    if (frac > 0.5 || (frac == 0.5 && (r > 0 || (r == 0 && fmod(n, 2.0) != 0.0)))) n += 1.0;
    uint64_t in = (uint64_t)n;
    if (in == k_ipow10[digits]) { /* rounded up to the next decade: 9.99.. -> 10.0 */
      in = k_ipow10[digits - 1];
      e++;
    } else if (in > k_ipow10[digits]) {
      e++;
      continue;
    }
    *n_out = in;
    *e_out = e;
    return 1;
  }
  return 0;
}

int lv_csv_format_double(char *buf, double x, int digits) {
  if (digits < 1) digits = 1;
  if (digits > 17) digits = 17;
  if (isnan(x)) {
    memcpy(buf, "nan", 4);
    return 3;
  }
  if (isinf(x)) {
    if (x < 0) {
      memcpy(buf, "-inf", 5);
      return 4;
    }
    memcpy(buf, "inf", 4);
    return 3;
  }
  char *o = buf;
  if (signbit(x)) *o++ = '-';
  if (x == 0) {
    *o++ = '0';
    *o = '\0';
    return (int)(o - buf);
  }
  if (digits > 15) return format_slow(buf, x, digits);
  uint64_t n;
  int e;
  if (!decompose(fabs(x), digits, &n, &e)) return format_slow(buf, x, digits);

  /* the digits, two at a time (half the 64-bit divisions) */
  static const char k_pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233"
                                "34353637383940414243444546474849505152535455565758596061626364656667"
                                "6869707172737475767778798081828384858687888990919293949596979899";
  char d[20];
  int left = digits;
  for (; left >= 2; left -= 2) {
    const unsigned r = (unsigned)(n % 100);
    n /= 100;
    memcpy(d + left - 2, k_pairs + 2 * r, 2);
  }
  if (left == 1) d[0] = (char)('0' + (int)n);
  int nz = digits; /* significant digits left after dropping trailing zeros */
  while (nz > 1 && d[nz - 1] == '0') nz--;

  if (e < -4 || e >= digits) { /* exponential form, as %e with digits-1 decimals */
    *o++ = d[0];
    if (nz > 1) {
      *o++ = '.';
      memcpy(o, d + 1, (size_t)(nz - 1));
      o += nz - 1;
    }
    *o++ = 'e';
    int ae = e;
    if (ae < 0) {
      *o++ = '-';
      ae = -ae;
    } else {
      *o++ = '+';
    }
    if (ae >= 100) *o++ = (char)('0' + ae / 100);
    *o++ = (char)('0' + (ae / 10) % 10);
    *o++ = (char)('0' + ae % 10);
  } else if (e >= 0) { /* e + 1 integer digits, then the rest as a fraction */
    memcpy(o, d, (size_t)(e + 1));
    o += e + 1;
    if (nz > e + 1) {
      *o++ = '.';
      memcpy(o, d + e + 1, (size_t)(nz - e - 1));
      o += nz - e - 1;
    }
  } else { /* 0.000ddd */
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -e - 1; i++) *o++ = '0';
    memcpy(o, d, (size_t)nz);
    o += nz;
  }
  *o = '\0';
  return (int)(o - buf);
}

/* Ride-quality text output and options shared by ride, simulate and report (ride_cli.h). */
#include "ride_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

bool ride_cli_units_option(const char *cmd, const char *arg, lv_ride_units *u) {
  if (lv_ride_units_parse(arg, u)) return true;
  cli_error(cmd, "--ride-units: expected m/s2 or mg, got '%s'", arg);
  return false;
}

bool ride_cli_limit_option(const char *cmd, const char *arg, double *limits) {
  char key[64];
  const char *eq = strchr(arg, '=');
  size_t kl = eq ? (size_t)(eq - arg) : 0;
  if (!eq || kl == 0 || kl >= sizeof key) {
    cli_error(cmd, "--limit: expected KEY=VALUE (e.g. a95_pk_pk=0.15), got '%s'", arg);
    return false;
  }
  memcpy(key, arg, kl);
  key[kl] = '\0';
  const int k = lv_ride_limit_index(key);
  if (k < 0) {
    char list[600] = "";
    for (int i = 0; i < LV_RIDE_LIMIT_COUNT; i++) {
      strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
      strncat(list, lv_ride_limit_names[i], sizeof list - strlen(list) - 1);
    }
    cli_error(cmd, "--limit: unknown key '%s'; expected one of %s (vibration_ may be left out)",
              key, list);
    return false;
  }
  char opt[96];
  snprintf(opt, sizeof opt, "--limit %s", lv_ride_limit_names[k]);
  return cli_parse_double(cmd, opt, eq + 1, 1e-12, 1e6, &limits[k]);
}

/* value k in the display unit, or the n/a text */
static const char *val(const lv_ride_result *r, int k, lv_ride_units u) {
  const double v = lv_ride_value(r, k);
  return isnan(v) ? "n/a" : cli_num(v * lv_ride_display_scale(k, u));
}

static void vib_line(const lv_ride_result *r, int which, lv_ride_units u, double h) {
  char na[96];
  const char *ua = lv_ride_display_unit(0, u);
  const char *why = lv_ride_vibration_na(r, which, h, na, sizeof na);
  const int k = which ? 2 : 0;
  printf("vibration (%s) %s max pk-pk ", lv_weighting_name(r->weighting),
         which ? "whole travel:  " : "constant speed:");
  if (why) printf("%s", why);
  else printf("%s %s, A95 %s %s", val(r, k, u), ua, val(r, k + 1, u), ua);
  printf(" (%zu values)\n", which ? r->n_pk_pk_travel : r->n_pk_pk);
}

void ride_cli_print_values(const lv_ride_result *r, lv_ride_units u, double hysteresis) {
  const char *ua = lv_ride_display_unit(0, u);
  vib_line(r, 0, u, hysteresis);
  vib_line(r, 1, u, hysteresis);
  printf("acceleration max %s %s, A95 %s %s; deceleration max %s %s, A95 %s %s\n", val(r, 4, u), ua,
         val(r, 5, u), ua, val(r, 6, u), ua, val(r, 7, u), ua);
  printf("jerk max %s m/s³; speed max %s m/s, V95 %s m/s\n", val(r, 8, u), val(r, 9, u),
         val(r, 10, u));
}

int ride_cli_print_check(const lv_ride_result *r, const double *limits, lv_ride_units u) {
  lv_ride_check_row rows[LV_RIDE_LIMIT_COUNT];
  int verdict;
  const size_t n = lv_ride_check(r, limits, rows, &verdict);
  if (!n) return -1;
  printf("\n%-28s %12s %12s %6s  %s\n", "limit", "value", "limit", "", "unit");
  for (size_t i = 0; i < n; i++) {
    const int k = rows[i].index;
    const double s = lv_ride_display_scale(k, u);
    printf("%-28s %12s %12s %6s  %s\n", lv_ride_limit_names[k],
           isnan(rows[i].value) ? "n/a" : cli_num(s * rows[i].value), cli_num(s * rows[i].limit),
           rows[i].verdict < 0 ? "n/a" : rows[i].verdict ? "pass" : "FAIL",
           lv_ride_display_unit(k, u));
  }
  printf("verdict: %s\n", verdict < 0 ? "n/a (no value available)" : verdict ? "pass" : "FAIL");
  return verdict;
}

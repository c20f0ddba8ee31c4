/* Ride-quality output shared by `ride`, `simulate` and `report`: --ride-units, --limit
 * KEY=VALUE, the values in text with "n/a (why)" for what does not exist, and the pass/fail
 * table against limits. */
#ifndef LIFTVIB_RIDE_CLI_H
#define LIFTVIB_RIDE_CLI_H

#include <stdbool.h>

#include "liftvib/ride.h"

/* --ride-units m/s2|mg; false (message printed) on anything else. */
bool ride_cli_units_option(const char *cmd, const char *arg, lv_ride_units *u);
/* --limit KEY=VALUE (VALUE > 0 in the SI unit of the ride JSON field KEY) into limits. */
bool ride_cli_limit_option(const char *cmd, const char *arg, double *limits);
/* The vibration, acceleration, jerk and speed lines of the text summary. */
void ride_cli_print_values(const lv_ride_result *r, lv_ride_units u, double hysteresis);
/* The limits table and the verdict (nothing when no limit is set). Returns the verdict
 * (1 pass, 0 fail, -1 none). */
int ride_cli_print_check(const lv_ride_result *r, const double *limits, lv_ride_units u);

#endif

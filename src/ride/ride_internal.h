/* Private helpers shared by the files of the ride module. */
#ifndef LIFTVIB_RIDE_INTERNAL_H
#define LIFTVIB_RIDE_INTERNAL_H

#include "liftvib/ride.h"

/* Appends one formatted warning (dropped silently when the list is full). */
void lv_ride_warn(lv_ride_warnings *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif

/* SI units of liftvib's column names (docs/interfaces.md, docs/file-formats.md), in ASCII,
 * for the unit fields of MAT files and the axis records of UFF 58 files. */
#ifndef LIFTVIB_COLUMNS_H
#define LIFTVIB_COLUMNS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* "s" for t, "m/s^2" for a_car, "N m" for torque, ...; "" when the name is not one of
 * liftvib's (the unit is then unknown). */
const char *lv_io_column_unit(const char *name);

/* The unit of a power spectral density of a signal in `unit`: "(m/s^2)^2/Hz", or "1/Hz"
 * for a dimensionless one, "" when unit is unknown (""). buf of at least 48 bytes. */
void lv_io_psd_unit(const char *unit, char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif

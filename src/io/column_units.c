/* Units of liftvib's column names (include/liftvib/columns.h): the interface columns of the
 * simulation, the canonical measurement names of `import`, and the spectra's f. */
#include "liftvib/columns.h"

#include <stdio.h>
#include <string.h>

static int prefix(const char *s, const char *p) { return strncmp(s, p, strlen(p)) == 0; }

const char *lv_io_column_unit(const char *name) {
  static const struct {
    const char *name, *unit;
  } EXACT[] = {{"t", "s"},          {"f", "Hz"},       {"car_rope", "m"},
               {"counterweight_rope", "m"}, {"theta_m", "rad"}, {"energy_residual", "J"},
               {"psd_db", "dB"}};
  if (!name) return "";
  for (size_t k = 0; k < sizeof EXACT / sizeof EXACT[0]; k++)
    if (strcmp(name, EXACT[k].name) == 0) return EXACT[k].unit;
  if (prefix(name, "a_")) return "m/s^2";
  if (prefix(name, "v_")) return "m/s";
  if (prefix(name, "i_")) return "A";
  if (prefix(name, "torque")) return "N m";
  if (prefix(name, "omega")) return "rad/s";
  return "";
}

void lv_io_psd_unit(const char *unit, char *buf, size_t size) {
  if (!unit || !unit[0]) snprintf(buf, size, "%s", "");
  else if (strcmp(unit, "1") == 0) snprintf(buf, size, "1/Hz");
  else if (strchr(unit, '/') || strchr(unit, ' ')) snprintf(buf, size, "(%s)^2/Hz", unit);
  else snprintf(buf, size, "%s^2/Hz", unit);
}

/* Internal: small helpers to write the report's HTML. */
#ifndef LIFTVIB_REPORT_HTML_H
#define LIFTVIB_REPORT_HTML_H

#include <stdio.h>

/* Writes s with &, <, >, " escaped. */
void lv_html_text(FILE *fp, const char *s);
/* <tr><th>key</th><td>value</td></tr> with printf-style value. */
void lv_html_row(FILE *fp, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* A figure with caption; the image lies beside index.html. */
void lv_html_figure(FILE *fp, const char *file, const char *caption);
/* Page head with the embedded style sheet and the figure-check script. */
void lv_html_begin(FILE *fp, const char *title);
void lv_html_end(FILE *fp);

#endif

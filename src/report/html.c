/* HTML pieces of the report page (self-contained: style inline, figures beside it). */
#include "html.h"

#include <stdarg.h>

void lv_html_text(FILE *fp, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", fp); break;
    case '<': fputs("&lt;", fp); break;
    case '>': fputs("&gt;", fp); break;
    case '"': fputs("&quot;", fp); break;
    default: fputc(*s, fp);
    }
  }
}

void lv_html_row(FILE *fp, const char *key, const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fputs("<tr><th>", fp);
  lv_html_text(fp, key);
  fputs("</th><td>", fp);
  lv_html_text(fp, buf);
  fputs("</td></tr>\n", fp);
}

void lv_html_figure(FILE *fp, const char *file, const char *caption) {
  fputs("<figure><img src=\"", fp);
  lv_html_text(fp, file);
  fputs("\" alt=\"", fp);
  lv_html_text(fp, caption);
  fputs("\"><figcaption>", fp);
  lv_html_text(fp, caption);
  fputs("</figcaption></figure>\n", fp);
}

void lv_html_begin(FILE *fp, const char *title) {
  fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>", fp);
  lv_html_text(fp, title);
  fputs("</title>\n<style>\n"
        "body{font-family:sans-serif;max-width:1250px;margin:2em auto;color:#222;line-height:1.4}\n"
        "h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;margin-top:2em}\n"
        "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;padding:3px 8px;"
        "text-align:left}th{background:#f3f3f3}\n"
        "td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
        "figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}"
        "figcaption{font-size:.9em;color:#555}\n"
        ".gap{background:#fff4e0;border-left:4px solid #e0a030;padding:.5em 1em}\n"
        "</style>\n"
        /* The page reports how many figures the browser decoded, so that a
         * headless test can check the rendering (data-figures-loaded). */
        "<script>window.addEventListener('load',function(){var im=document.images,n=0;"
        "for(var i=0;i<im.length;i++)if(im[i].complete&&im[i].naturalWidth>0)n++;"
        "document.body.setAttribute('data-figures-loaded',n);"
        "document.body.setAttribute('data-figures-total',im.length);});</script>\n"
        "</head><body>\n<h1>",
        fp);
  lv_html_text(fp, title);
  fputs("</h1>\n", fp);
}

void lv_html_end(FILE *fp) { fputs("</body></html>\n", fp); }

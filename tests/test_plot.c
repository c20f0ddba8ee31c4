/* Figures (include/liftvib/plot.h): line, multi-panel and heat-map PNGs are written, are valid
 * PNG files of the requested size (signature and IHDR read back), are not blank, and failed
 * saves leave nothing behind. The images are also meant to be looked at: they stay in the
 * test scratch directory (plot_*.png). A small heat map is read back pixel by pixel (libpng)
 * to check that every cell is drawn. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <png.h>

#include "liftvib/plot.h"
#include "liftvib/plots.h"
#include "test_support.h"

static const double PI = 3.14159265358979323846;

static unsigned long be32(const unsigned char *b) {
  return ((unsigned long)b[0] << 24) | ((unsigned long)b[1] << 16) | ((unsigned long)b[2] << 8) |
         (unsigned long)b[3];
}

/* Asserts that path is a PNG of w x h pixels, at least min_bytes long. The signature and the
 * IHDR chunk (always first) come from the PNG specification. */
static void assert_png(const char *path, int w, int h, long min_bytes) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  unsigned char b[33];
  assert_int_equal(fread(b, 1, sizeof b, f), sizeof b);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  assert_memory_equal(b, sig, 8);
  assert_int_equal(be32(b + 8), 13); /* IHDR length */
  assert_memory_equal(b + 12, "IHDR", 4);
  assert_int_equal(be32(b + 16), (unsigned long)w);
  assert_int_equal(be32(b + 20), (unsigned long)h);
  /* A blank white 1200x800 PNG compresses to ~5 kB; text, lines and fills give far more. */
  if (size < min_bytes) fail_msg("%s: only %ld bytes, the image looks blank", path, size);
}

static void test_line_figure(void **state) {
  (void)state;
  enum { N = 2000 };
  double *t = malloc(N * sizeof *t), *a = malloc(N * sizeof *a), *b = malloc(N * sizeof *b);
  for (int i = 0; i < N; i++) {
    t[i] = 10.0 * i / (N - 1);
    a[i] = 0.3 * sin(2 * PI * 1.3 * t[i]) * exp(-0.1 * t[i]);
    b[i] = 0.2 * cos(2 * PI * 0.7 * t[i]);
  }
  for (int i = 900; i < 950; i++) b[i] = NAN; /* a gap in the line */
  lv_error err;
  lv_figure *fig = lv_figure_create(1, 1, 0, 0, &err);
  assert_non_null(fig);
  lv_panel *p = lv_figure_panel(fig, 0);
  assert_non_null(p);
  assert_int_equal(lv_panel_set_labels(p, "time (s)", "acceleration (m/s²)", "Car acceleration"),
                   LV_OK);
  assert_int_equal(lv_panel_plot(p, t, a, N, "a_car"), LV_OK);
  lv_line_style dashed = {.color = LV_COLOR_ORANGE, .line = LV_LINE_DASHED, .label = "a_cw (gap)"};
  assert_int_equal(lv_panel_line(p, t, b, N, &dashed), LV_OK);
  lv_line_style dots = {.color = LV_COLOR_GREEN, .line = LV_LINE_NONE, .marker = LV_MARKER_SQUARE,
                        .label = "samples"};
  double sx[5] = {1, 3, 5, 7, 9}, sy[5] = {-0.25, -0.2, -0.22, -0.18, -0.24};
  assert_int_equal(lv_panel_line(p, sx, sy, 5, &dots), LV_OK);
  lv_line_style lim = {.color = LV_COLOR_RED, .line = LV_LINE_DOTTED, .label = "limit 0.25"};
  assert_int_equal(lv_panel_hline(p, 0.25, &lim), LV_OK);
  assert_int_equal(lv_panel_vline(p, 5.0, NULL), LV_OK);
  lv_line_style pk = {.color = LV_COLOR_RED, .marker = LV_MARKER_CIRCLE, .label = "max pk-pk"};
  assert_int_equal(lv_panel_point(p, t[96], a[96], &pk), LV_OK);
  assert_int_equal(lv_panel_text(p, t[96] + 0.15, a[96], 0.0, "0.57 m/s² pk-pk"), LV_OK);
  assert_int_equal(lv_panel_note(p, 0.02, 0.06, 0.0, "note at the bottom left"), LV_OK);
  const char *path = test_scratch_path("plot_line.png");
  remove(path);
  lv_status st = lv_figure_save_png(fig, path, &err);
  if (st != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  assert_png(path, LV_FIGURE_DEFAULT_WIDTH, LV_FIGURE_DEFAULT_HEIGHT, 20000);
  free(t);
  free(a);
  free(b);
}

static void test_multi_panel_bands(void **state) {
  (void)state;
  enum { N = 3000 };
  double t[N], v[N], acc[N], jerk[N], pos[N];
  for (int i = 0; i < N; i++) {
    t[i] = 12.0 * i / (N - 1);
    double s = t[i] < 2 ? t[i] / 2 : (t[i] > 10 ? (12 - t[i]) / 2 : 1);
    v[i] = 1.6 * s;
    acc[i] = (t[i] < 2 ? 0.8 : (t[i] > 10 ? -0.8 : 0)) + 0.02 * sin(2 * PI * 9.25 * t[i]);
    jerk[i] = 5 * cos(2 * PI * 3 * t[i]);
    pos[i] = 1e-3 * (1 + t[i]) * (1 + t[i]); /* positive: log axis */
  }
  lv_error err;
  lv_figure *fig = lv_figure_create(4, 1, 1200, 1400, &err);
  assert_non_null(fig);
  assert_int_equal(lv_figure_set_title(fig, "Travel 6.6 m → 2.0 m, 1:1 laboratory rig"), LV_OK);
  const char *names[4] = {"speed (m/s)", "acceleration (m/s²)", "jerk (m/s³)", "position (m)"};
  const double *ys[4] = {v, acc, jerk, pos};
  for (int k = 0; k < 4; k++) {
    lv_panel *p = lv_figure_panel(fig, k);
    assert_non_null(p);
    lv_panel_set_labels(p, k == 3 ? "time (s)" : NULL, names[k], k == 0 ? "Ride quality" : NULL);
    lv_panel_band(p, 0, 2, LV_COLOR_GREEN, "acceleration");
    lv_panel_band(p, 2, 10, LV_COLOR_AUTO, "constant speed");
    lv_panel_band(p, 10, 12, LV_COLOR_RED, "deceleration");
    lv_panel_plot(p, t, ys[k], N, k == 1 ? "a_car" : NULL);
  }
  lv_panel_set_logy(lv_figure_panel(fig, 3), 1);
  lv_panel_set_ylim(lv_figure_panel(fig, 0), 0, NAN);
  const char *path = test_scratch_path("plot_bands.png");
  remove(path);
  lv_status st = lv_figure_save_png(fig, path, &err);
  if (st != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  assert_png(path, 1200, 1400, 30000);
}

static void test_heatmap(void **state) {
  (void)state;
  enum { NX = 300, NY = 200 };
  double *x = malloc(NX * sizeof *x), *y = malloc(NY * sizeof *y);
  double *z = malloc(NX * NY * sizeof *z);
  double ridge[NX], exc[NX];
  for (int i = 0; i < NX; i++) x[i] = 15.0 * i / (NX - 1);
  for (int j = 0; j < NY; j++) y[j] = 100.0 * j / (NY - 1);
  for (int i = 0; i < NX; i++) {
    ridge[i] = 20 + 2 * x[i];
    exc[i] = 4 * x[i];
    for (int j = 0; j < NY; j++) {
      double d1 = (y[j] - ridge[i]) / 3, d2 = (y[j] - exc[i]) / 2;
      z[i * NY + j] = -80 + 50 * exp(-d1 * d1) + 35 * exp(-d2 * d2);
    }
  }
  z[5 * NY + 5] = NAN; /* a missing cell */
  lv_error err;
  lv_figure *fig = lv_figure_create(1, 1, 1000, 700, &err);
  assert_non_null(fig);
  lv_panel *p = lv_figure_panel(fig, 0);
  lv_panel_set_labels(p, "time (s)", "frequency (Hz)", "Spectrogram of a_car (Burg, order 40)");
  assert_int_equal(lv_panel_heatmap(p, x, NX, y, NY, z, -80, NAN, "PSD (dB re 1 (m/s²)²/Hz)"),
                   LV_OK);
  lv_line_style nat = {.color = LV_COLOR_WHITE, .width = 2, .label = "natural frequency"};
  lv_panel_line(p, x, ridge, NX, &nat);
  lv_line_style ex = {.color = LV_COLOR_BLACK, .line = LV_LINE_DASHED, .label = "excitation"};
  lv_panel_line(p, x, exc, NX, &ex);
  const char *path = test_scratch_path("plot_heatmap.png");
  remove(path);
  lv_status st = lv_figure_save_png(fig, path, &err);
  if (st != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  assert_png(path, 1000, 700, 30000);
  free(x);
  free(y);
  free(z);
}

/* The pixels of a PNG as 8-bit RGB rows (libpng's simplified API); free() the result. */
static unsigned char *read_rgb(const char *path, int *w, int *h) {
  png_image im;
  memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path)) fail_msg("%s: %s", path, im.message);
  im.format = PNG_FORMAT_RGB;
  unsigned char *px = malloc(PNG_IMAGE_SIZE(im));
  assert_non_null(px);
  if (!png_image_finish_read(&im, NULL, px, 0, NULL)) fail_msg("%s: %s", path, im.message);
  *w = (int)im.width;
  *h = (int)im.height;
  return px;
}

/* Runs of one colour along a line of n pixels (stride apart), counted when at least 20
 * pixels long and coloured (not white, black or grey: the axes, text and background are
 * grey tones, every colour map entry is not). Their colours go into col (up to 16). */
static int colour_runs(const unsigned char *p, int n, int stride, unsigned long *col) {
  int runs = 0;
  for (int i = 0; i < n;) {
    const unsigned char *a = p + (size_t)i * (size_t)stride * 3;
    int len = 1;
    while (i + len < n && memcmp(p + (size_t)(i + len) * (size_t)stride * 3, a, 3) == 0) len++;
    bool grey = abs(a[0] - a[1]) < 10 && abs(a[1] - a[2]) < 10;
    if (len >= 20 && !grey && runs < 16)
      col[runs++] = ((unsigned long)a[0] << 16) | ((unsigned long)a[1] << 8) | a[2];
    i += len;
  }
  return runs;
}

/* A 3 x 2 map of six different values shows six cells of six colours: 3 across on every
 * line through the map, 2 down. Drawing the values as PLplot grid nodes instead of cells
 * showed 2 x 1 cells stretched over the map (the last column and row lost). */
static void test_heatmap_cells(void **state) {
  (void)state;
  const double x[3] = {10, 20, 30}, y[2] = {1, 2};
  const double z[6] = {0, 3, 1, 4, 2, 5}; /* z[ix * 2 + iy] = ix + 3 iy: all different */
  lv_error err;
  lv_figure *fig = lv_figure_create(1, 1, 900, 600, &err);
  assert_non_null(fig);
  lv_panel *p = lv_figure_panel(fig, 0);
  lv_panel_set_labels(p, "x", "y", "six cells");
  assert_int_equal(lv_panel_heatmap(p, x, 3, y, 2, z, NAN, NAN, "z"), LV_OK);
  const char *path = test_scratch_path("plot_heatmap_cells.png");
  remove(path);
  if (lv_figure_save_png(fig, path, &err) != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  int w, h;
  unsigned char *px = read_rgb(path, &w, &h);
  assert_int_equal(w, 900);
  assert_int_equal(h, 600);
  /* the number of cells on most lines through the map (lines along its edges also cross
   * the tick marks, which cut the runs) */
  int rows_with[17] = {0}, cols_with[17] = {0};
  unsigned long colours[16], seen[32];
  int times[32] = {0};
  size_t n_seen = 0;
  for (int r = 0; r < h; r++) { /* the rows (the colour bar's runs are short) */
    int k = colour_runs(px + (size_t)r * (size_t)w * 3, w, 1, colours);
    rows_with[k]++;
    for (int i = 0; i < k; i++) { /* colours and on how many rows (the boundary between two
                                     cells is a row or two of blended colours) */
      size_t j = 0;
      while (j < n_seen && seen[j] != colours[i]) j++;
      if (j == n_seen && n_seen < 32) seen[n_seen++] = colours[i];
      if (j < 32) times[j]++;
    }
  }
  int cell_colours = 0;
  for (size_t j = 0; j < n_seen; j++) cell_colours += times[j] >= 20;
  for (int c = 0; c < w * 4 / 5; c++) /* the columns left of the colour bar */
    cols_with[colour_runs(px + (size_t)c * 3, h, w, colours)]++;
  int across = 1, down = 1;
  for (int k = 1; k <= 16; k++) {
    if (rows_with[k] > rows_with[across]) across = k;
    if (cols_with[k] > cols_with[down]) down = k;
  }
  assert_int_equal(across, 3);
  assert_int_equal(down, 2);
  assert_int_equal(cell_colours, 6);
  free(px);
}

/* A grid layout with a heat map beside line plots and a jet colour map. */
static void test_grid_layout(void **state) {
  (void)state;
  double x[50], y[50], z[50 * 40], f[40];
  for (int i = 0; i < 50; i++) {
    x[i] = i;
    y[i] = sqrt((double)i);
  }
  for (int j = 0; j < 40; j++) f[j] = 1 + j;
  for (int i = 0; i < 50; i++)
    for (int j = 0; j < 40; j++) z[i * 40 + j] = sin(0.2 * i) * cos(0.3 * j);
  lv_error err;
  lv_figure *fig = lv_figure_create(2, 2, 0, 0, &err);
  assert_non_null(fig);
  for (int k = 0; k < 4; k++) {
    lv_panel *p = lv_figure_panel(fig, k);
    char title[32];
    snprintf(title, sizeof title, "panel %d", k);
    lv_panel_set_labels(p, "x (m)", "y (m)", title);
    if (k == 3) {
      lv_panel_set_colormap(p, LV_CMAP_JET);
      lv_panel_heatmap(p, x, 50, f, 40, z, NAN, NAN, "value (1)");
    } else {
      for (int s = 0; s < 3 + k; s++) {
        double ys[50];
        char lab[32];
        for (int i = 0; i < 50; i++) ys[i] = y[i] * (1 + 0.3 * s);
        snprintf(lab, sizeof lab, "series %d", s);
        lv_panel_plot(p, x, ys, 50, lab);
      }
    }
  }
  lv_panel_set_legend(lv_figure_panel(fig, 1), LV_LEGEND_BOTTOM_RIGHT);
  const char *path = test_scratch_path("plot_grid.png");
  remove(path);
  lv_status st = lv_figure_save_png(fig, path, &err);
  if (st != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  assert_png(path, LV_FIGURE_DEFAULT_WIDTH, LV_FIGURE_DEFAULT_HEIGHT, 20000);
}

/* Saving into a directory that does not exist, or cannot be written, fails with LV_ERR_IO and
 * leaves no file (not even the temporary one). */
static void test_save_unwritable(void **state) {
  (void)state;
  double x[2] = {0, 1}, y[2] = {0, 1};
  lv_error err;
  lv_figure *fig = lv_figure_create(1, 1, 400, 300, &err);
  lv_panel_plot(lv_figure_panel(fig, 0), x, y, 2, NULL);
  assert_int_equal(lv_figure_save_png(fig, "/dev/null/plot.png", &err), LV_ERR_IO);
  assert_non_null(strstr(err.message, "/dev/null/plot.png"));

  const char *dir = test_scratch_path("plot_readonly");
  mkdir(dir, 0755);
  chmod(dir, 0555);
  char path[4200];
  snprintf(path, sizeof path, "%s/plot.png", dir);
  FILE *probe = fopen(path, "wb"); /* root may write anyway: then the check is meaningless */
  if (probe) {
    fclose(probe);
    remove(path);
  } else {
    assert_int_equal(lv_figure_save_png(fig, path, &err), LV_ERR_IO);
    struct stat sb;
    assert_int_not_equal(stat(path, &sb), 0);
  }
  chmod(dir, 0755);
  lv_figure_free(fig);
}

/* Building errors are remembered and reported by save; several figures in one process work
 * (the two saves above and below each used their own PLplot stream). */
static void test_building_errors(void **state) {
  (void)state;
  lv_error err;
  assert_null(lv_figure_create(0, 1, 0, 0, &err));
  assert_int_equal(err.status, LV_ERR_INPUT);
  assert_null(lv_figure_create(4, 4, 0, 0, &err)); /* more than LV_FIGURE_MAX_PANELS */
  lv_figure *fig = lv_figure_create(1, 1, 0, 0, &err);
  assert_null(lv_figure_panel(fig, 1));
  double x[1] = {0};
  assert_int_equal(lv_panel_line(lv_figure_panel(fig, 0), x, x, 0, NULL), LV_ERR_INPUT);
  const char *path = test_scratch_path("plot_never.png");
  remove(path);
  assert_int_equal(lv_figure_save_png(fig, path, &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "panel 1 does not exist"));
  struct stat sb;
  assert_int_not_equal(stat(path, &sb), 0);
  lv_figure_free(fig);

  fig = lv_figure_create(1, 1, 0, 0, &err);
  lv_panel *p = lv_figure_panel(fig, 0);
  assert_int_equal(lv_panel_set_xlim(p, 2, 1), LV_ERR_INPUT);
  lv_figure_free(fig);

  /* An empty figure is still a valid image (axes 0..1). */
  fig = lv_figure_create(1, 1, 300, 200, &err);
  path = test_scratch_path("plot_empty.png");
  assert_int_equal(lv_figure_save_png(fig, path, &err), LV_OK);
  lv_figure_free(fig);
  assert_png(path, 300, 200, 1000);
}

/* Degenerate data must still give a valid image: a constant series, an all-NaN series, huge
 * and tiny magnitudes, one-sided limits, log axes with non-positive values. */
static void test_degenerate_data(void **state) {
  (void)state;
  double x[4] = {0, 1, 2, 3}, flat[4] = {2, 2, 2, 2}, nan4[4] = {NAN, NAN, NAN, NAN};
  double huge[4] = {-1e300, 1e300, 0, 5e299}, tiny[4] = {1e-300, 2e-300, 0, -1e-300};
  lv_error err;
  lv_figure *fig = lv_figure_create(2, 2, 800, 600, &err);
  lv_panel_plot(lv_figure_panel(fig, 0), x, flat, 4, "flat");
  lv_panel_plot(lv_figure_panel(fig, 0), x, nan4, 4, "all NaN");
  lv_panel_plot(lv_figure_panel(fig, 1), x, huge, 4, "huge");
  lv_panel_plot(lv_figure_panel(fig, 2), x, tiny, 4, "tiny");
  lv_panel_set_xlim(lv_figure_panel(fig, 2), NAN, 10);
  lv_panel_set_logy(lv_figure_panel(fig, 3), 1);
  lv_panel_plot(lv_figure_panel(fig, 3), x, tiny, 4, "log of tiny, with 0 and < 0");
  const char *path = test_scratch_path("plot_degenerate.png");
  lv_status st = lv_figure_save_png(fig, path, &err);
  if (st != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  assert_png(path, 800, 600, 5000);
}

/* PSD axis units from the interface column names (docs/interfaces.md) */
static void test_psd_units(void **state) {
  (void)state;
  const char *cases[][2] = {{"a_car", "m/s²"},     {"a_cw", "m/s²"},  {"run.csv:a_car", "m/s²"},
                            {"v_ref", "m/s"},      {"torque", "N m"}, {"torque_ripple", "N m"},
                            {"i_q", "A"},          {"omega_m", "rad/s"},
                            {"car_rope", "m"},     {"x", NULL},       {"energy_residual", NULL}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    const char *u = lv_plot_column_unit(cases[k][0]);
    if (cases[k][1] == NULL)
      assert_null(u);
    else
      assert_string_equal(u, cases[k][1]);
  }
  char buf[64];
  lv_plot_psd_db_label("a_car", buf, sizeof buf);
  assert_string_equal(buf, "dB re 1 (m/s²)²/Hz");
  lv_plot_psd_db_label(NULL, buf, sizeof buf);
  assert_string_equal(buf, "dB re 1 unit²/Hz");
}

/* The format follows the extension (case-insensitive); anything else is unknown. */
static void test_format_of_extension(void **state) {
  (void)state;
  assert_int_equal(lv_plot_format_of("a.png"), LV_PLOT_PNG);
  assert_int_equal(lv_plot_format_of("dir/a.SVG"), LV_PLOT_SVG);
  assert_int_equal(lv_plot_format_of("x.y/a.pdf"), LV_PLOT_PDF);
  assert_int_equal(lv_plot_format_of("a.svgz"), LV_PLOT_FORMAT_UNKNOWN);
  assert_int_equal(lv_plot_format_of("a.jpg"), LV_PLOT_FORMAT_UNKNOWN);
  assert_int_equal(lv_plot_format_of("out"), LV_PLOT_FORMAT_UNKNOWN);
  assert_int_equal(lv_plot_format_of("x.png/out"), LV_PLOT_FORMAT_UNKNOWN);
  assert_int_equal(lv_plot_format_of("dir/.png"), LV_PLOT_FORMAT_UNKNOWN);
  lv_error err;
  assert_int_equal(lv_plot_check_path("--plot", "s.png", &err), LV_OK);
  assert_int_equal(lv_plot_check_path("--plot", "s.eps", &err), LV_ERR_INPUT);
  assert_non_null(strstr(err.message, "--plot s.eps"));
  assert_non_null(strstr(err.message, ".png, .svg or .pdf"));
  char buf[64];
  assert_int_equal(lv_plot_prefix_path("out/s.svg", "speed", buf, sizeof buf, &err), LV_OK);
  assert_string_equal(buf, "out/s-speed.svg");
  assert_int_equal(lv_plot_prefix_path("out/s", "speed", buf, sizeof buf, &err), LV_OK);
  assert_string_equal(buf, "out/s-speed.png");
  assert_int_equal(lv_plot_prefix_path("out/s.PDF", "accel", buf, sizeof buf, &err), LV_OK);
  assert_string_equal(buf, "out/s-accel.pdf");
  /* saving refuses an unknown extension without writing anything */
  double x[2] = {0, 1};
  lv_figure *fig = lv_figure_create(1, 1, 400, 300, &err);
  lv_panel_plot(lv_figure_panel(fig, 0), x, x, 2, NULL);
  const char *bad = test_scratch_path("plot_bad.jpg");
  remove(bad);
  assert_int_equal(lv_figure_save_png(fig, bad, &err), LV_ERR_INPUT);
  FILE *f = fopen(bad, "rb");
  assert_null(f);
  lv_figure_free(fig);
}

/* The file starts with the magic bytes of its format. */
static void assert_magic(const char *path, const char *magic) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  char b[16] = {0};
  assert_true(fread(b, 1, strlen(magic), f) == strlen(magic));
  fclose(f);
  assert_memory_equal(b, magic, strlen(magic));
}

/* SVG and PDF through PLplot's cairo devices, into folders that did not exist yet. */
/* A legend that would hide data in every corner: the y range is raised for it (looked at in
 * plot_legend_room.png); LV_LEGEND_ABOVE on a heat map; x tick labels with a common exponent. */
static void test_legend_room(void **state) {
  (void)state;
  enum { N = 400 };
  double x[N], y[N], z[4 * 5];
  for (int i = 0; i < N; i++) {
    x[i] = 3e-5 * i / (N - 1);
    y[i] = 2e-5 * sin(0.1 * i);
  }
  for (int i = 0; i < 20; i++) z[i] = i;
  lv_error err;
  lv_figure *fig = lv_figure_create(1, 2, 1200, 500, &err);
  assert_non_null(fig);
  lv_panel *p = lv_figure_panel(fig, 0);
  lv_panel_set_labels(p, "x (m)", "y (m)", "legend above the data");
  lv_panel_plot(p, x, y, N, "a legend entry long enough to cover the data in every corner");
  lv_panel *h = lv_figure_panel(fig, 1);
  double hx[4] = {0, 1, 2, 3}, hy[5] = {0, 10, 20, 30, 40};
  assert_int_equal(lv_panel_heatmap(h, hx, 4, hy, 5, z, NAN, NAN, "z"), LV_OK);
  for (int k = 0; k < 4; k++) {
    double ly[2] = {5.0 + 10 * k, 5.0 + 10 * k}, lx[2] = {0, 3};
    char lbl[16];
    snprintf(lbl, sizeof lbl, "line %d", k);
    lv_panel_plot(h, lx, ly, 2, lbl);
  }
  assert_int_equal(lv_panel_set_legend(h, LV_LEGEND_ABOVE), LV_OK);
  assert_int_equal(lv_panel_set_legend(h, (lv_legend_pos)(LV_LEGEND_ABOVE + 1)), LV_ERR_INPUT);
  lv_figure_free(fig); /* the refused position is recorded: a fresh figure to save */
  fig = lv_figure_create(1, 2, 1200, 500, &err);
  p = lv_figure_panel(fig, 0);
  lv_panel_plot(p, x, y, N, "a legend entry long enough to cover the data in every corner");
  h = lv_figure_panel(fig, 1);
  lv_panel_heatmap(h, hx, 4, hy, 5, z, NAN, NAN, "z");
  lv_panel_plot(h, hx, hy, 4, "line");
  lv_panel_set_legend(h, LV_LEGEND_ABOVE);
  const char *path = test_scratch_path("plot_legend_room.png");
  remove(path);
  if (lv_figure_save_png(fig, path, &err) != LV_OK) fail_msg("%s", err.message);
  lv_figure_free(fig);
  assert_png(path, 1200, 500, 10000);
}

static void test_save_svg_pdf_new_folder(void **state) {
  (void)state;
  double x[3] = {0, 1, 2}, y[3] = {0, 1, 0.5};
  lv_error err;
  lv_figure *fig = lv_figure_create(1, 1, 600, 400, &err);
  lv_panel_set_labels(lv_figure_panel(fig, 0), "time (s)", "acceleration (m/s²)", "t");
  lv_panel_plot(lv_figure_panel(fig, 0), x, y, 3, "line");
  char svg[4200], pdf[4200], png[4200];
  const char *root = test_scratch_path("plot_newdir");
  snprintf(svg, sizeof svg, "%s/a/b/f.svg", root);
  snprintf(pdf, sizeof pdf, "%s/c/f.pdf", root);
  snprintf(png, sizeof png, "%s/c/f.png", root);
  remove(svg), remove(pdf), remove(png);
  assert_int_equal(lv_figure_save(fig, svg, &err), LV_OK);
  assert_int_equal(lv_figure_save(fig, pdf, &err), LV_OK);
  assert_int_equal(lv_figure_save(fig, png, &err), LV_OK);
  lv_figure_free(fig);
  FILE *f = fopen(svg, "rb");
  char head[6] = {0};
  assert_non_null(f);
  assert_int_equal(fread(head, 1, 5, f), 5);
  fclose(f);
  assert_true(strncmp(head, "<?xml", 5) == 0 || strncmp(head, "<svg", 4) == 0);
  assert_magic(pdf, "%PDF-");
  assert_png(png, 600, 400, 3000);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_psd_units),
      cmocka_unit_test(test_line_figure),     cmocka_unit_test(test_multi_panel_bands),
      cmocka_unit_test(test_heatmap),         cmocka_unit_test(test_grid_layout),
      cmocka_unit_test(test_heatmap_cells),
      cmocka_unit_test(test_save_unwritable), cmocka_unit_test(test_building_errors),
      cmocka_unit_test(test_degenerate_data),
      cmocka_unit_test(test_format_of_extension), cmocka_unit_test(test_save_svg_pdf_new_folder),
      cmocka_unit_test(test_legend_room),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* liftvib command line: dispatches to one subcommand per file (cli/cmd_*.c). */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include <cblas.h>

#include "cli.h"
#include "commands.h"
#include "liftvib_version.h"

static const cli_command commands[] = {
    {"check", "validate an installation file and print its derived quantities", cmd_check},
    {"modes", "natural frequencies and mode shapes at one position", cmd_modes},
    {"sweep", "natural frequencies against position over the travel, with plots", cmd_sweep},
    {"simulate", "electromechanical travel simulation (1:1): time series, summary, figures", cmd_simulate},
    {"resonance", "where along the travel machine harmonics meet natural frequencies", cmd_resonance},
    {"study", "parameter sweeps and Monte Carlo over installations, on all cores or MPI", cmd_study},
    {"import", "a recording to a liftvib time series: column mapping, units, time", cmd_import},
    {"report", "the full analysis of an installation: figures, summary.json, index.html", cmd_report},
    {"filter", "Butterworth low-, high- or band-pass filtering of a CSV column", cmd_filter},
    {"psd", "power spectral density of a CSV column (Welch or Burg)", cmd_psd},
    {"spectrogram", "Burg or short-time FFT spectrogram of a CSV column", cmd_spectrogram},
    {"ride", "ride quality of a travel after ISO 18738-1 (weighted vibration, jerk, V95)", cmd_ride},
    {"identify", "EA, damping and sheave friction from measurements (ea, decay, friction)", cmd_identify},
    {"torque", "machine torque from three phase currents (Clarke/Park) and its ripple harmonics", cmd_torque},
    {"compare", "measured against simulated signal: overlay, PSDs, spectrograms, band RMS ratios", cmd_compare},
};

static void usage(FILE *out) {
  fprintf(out,
          "liftvib %s: machine-generated vertical vibration of traction lifts\n\n"
          "usage: liftvib COMMAND [options]      (liftvib COMMAND --help for details)\n\n"
          "commands:\n",
          LIFTVIB_VERSION_STRING);
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    fprintf(out, "  %-12s %s\n", commands[i].name, commands[i].summary);
  fprintf(out, "\nWithout an installation FILE, commands use the built-in default: the 1:1\n"
               "laboratory rig of the reference thesis (car 70.5 kg, rope 8.6 m).\n"
               "Every command accepts --max-memory SIZE (e.g. 512M, 8G; default 2G), the\n"
               "budget checked before large allocations (docs/limits.md).\n"
               "Exit codes: 0 success, 1 numerical failure, 2 bad input, 130/143 interrupted;\n"
               "on failure no output file is left (all outputs are committed together).\n");
}

size_t cli_max_memory = LV_MAX_MEMORY_DEFAULT;

/* Takes --max-memory SIZE (or --max-memory=SIZE) out of argv: it applies to every command.
 * Returns false (message printed) on a bad value. */
static bool take_max_memory(const char *cmd, int *argc, char **argv) {
  int out = 0;
  for (int i = 0; i < *argc; i++) {
    const char *val = NULL;
    if (strcmp(argv[i], "--max-memory") == 0) {
      if (i + 1 >= *argc) {
        cli_error(cmd, "--max-memory needs a value (e.g. 4G)");
        return false;
      }
      val = argv[++i];
    } else if (strncmp(argv[i], "--max-memory=", 13) == 0) {
      val = argv[i] + 13;
    } else {
      argv[out++] = argv[i];
      continue;
    }
    lv_error err;
    if (lv_mem_parse(val, &cli_max_memory, &err) != LV_OK) {
      cli_error(cmd, "%s", err.message);
      return false;
    }
  }
  argv[out] = NULL;
  *argc = out;
  return true;
}

/* Runs one command inside an output transaction: its outputs are renamed into place only
 * when it succeeds, removed when it fails or is interrupted. */
static int run_command(const cli_command *c, int argc, char **argv) {
  if (!take_max_memory(c->name, &argc, argv)) return CLI_BAD_INPUT;
  lv_interrupt_install();
  lv_outtx_begin();
  int rc = c->run(argc, argv);
  lv_error err;
  lv_error_clear(&err);
  /* From here on the command is done: a signal now would otherwise kill the process with
   * its outputs half renamed, or report an interrupt for outputs that are complete. One
   * received before counts (rollback, 128 + signal); later ones are ignored. */
  int sig = lv_interrupt_hold();
  if (sig) rc = CLI_FAIL;
  if (rc == CLI_OK && lv_outtx_commit(&err) != LV_OK) {
    rc = cli_report(c->name, err.status, &err);
  }
  if (rc != CLI_OK) lv_outtx_rollback();
  if (sig) {
    cli_error(c->name, "interrupted (%s); no output file written",
              sig == SIGINT ? "SIGINT" : "SIGTERM");
    return 128 + sig;
  }
  return rc;
}

int main(int argc, char **argv) {
  /* liftvib's LAPACK calls are small (banded and dense matrices of tens to
   * a few thousand rows): OpenBLAS's worker threads gain nothing there and
   * spin (sched_yield) between calls, taking a second core (measured: 22 %
   * of a travel simulation's samples in the kernel). */
  openblas_set_num_threads(1);
  if (argc < 2) {
    usage(stderr);
    return CLI_BAD_INPUT;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
      strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return CLI_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("liftvib %s\n", LIFTVIB_VERSION_STRING);
    return CLI_OK;
  }
  for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
    if (strcmp(argv[1], commands[i].name) == 0) return run_command(&commands[i], argc - 1, argv + 1);
  fprintf(stderr, "liftvib: error: unknown command '%s' (liftvib --help lists them)\n", argv[1]);
  return CLI_BAD_INPUT;
}

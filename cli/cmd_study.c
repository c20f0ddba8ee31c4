/* liftvib study: parameter sweeps and Monte Carlo over installations
 * (docs/study.md). Parses the options, shows progress, and leaves the work to
 * src/study: cases on threads, on MPI ranks or in shards, results and figures. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "liftvib/study.h"
#include "progress.h"

static const char *HELP =
    "usage: liftvib study STUDY.yaml [--out DIR] [--jobs N] [--shard I/K] [--resume] [--quiet]\n"
    "       liftvib study STUDY.yaml --merge [--out DIR] [SHARD_DIR ...]\n"
    "       liftvib study STUDY.yaml --case N\n"
    "\n"
    "Runs the cases of a design study: a base installation file and the keys that vary\n"
    "(lists, ranges, distributions), a grid, random or Latin-hypercube design, and what to\n"
    "compute per case (modes, resonance, simulate). Every case is validated like an\n"
    "installation file before any runs. Writes DIR/results.csv and DIR/results.jsonl (one\n"
    "row per case, in case order), DIR/worst.csv and the figures of the study file, and\n"
    "each finished case to DIR/cases/. File format and examples: docs/study.md.\n"
    "\n"
    "  --out DIR      output directory (default: STUDY-results in the current directory)\n"
    "  --jobs N       threads, 1..1024 (default: all cores; 1 per rank under mpirun)\n"
    "  --shard I/K    run only the cases c with c mod K = I (0 <= I < K), for job arrays;\n"
    "                 the results are written by --merge\n"
    "  --merge        join the cases of DIR/cases and of every SHARD_DIR/cases given and\n"
    "                 write the results into DIR\n"
    "  --resume       keep the cases already in DIR/cases and run only the others\n"
    "  --case N       print the installation file of case N (to run it by hand)\n"
    "  --quiet        no progress on standard error\n"
    "\n"
    "Under mpirun (built with MPI) the ranks share the cases; rank 0 writes. A case that\n"
    "fails has its error as status in its row; the study goes on (exit 0, with a warning).\n"
    "Exit codes: 0 success, 1 numerical or output failure, 2 bad input.\n";

/* The study's counts as the text of the one progress display (progress.h). */
static void progress(void *ctx, const lv_study_progress *p, bool final) {
  cli_progress *ps = ctx;
  char skipped[48] = "", remote[48] = "";
  if (p->skipped) snprintf(skipped, sizeof skipped, " (%zu done before)", p->skipped);
  if (p->remote) snprintf(remote, sizeof remote, " (%zu by other ranks)", p->remote);
  cli_progress_text(ps, "%zu/%zu cases%s%s, %zu failed", p->done, p->total, skipped, remote,
                    p->failed);
  if (final) cli_progress_summary(ps);
  else cli_progress_update(ps, p->total ? (double)p->done / (double)p->total : 1.0);
}

static bool parse_shard(const char *text, size_t *i, size_t *k) {
  char *end;
  long a = strtol(text, &end, 10);
  if (end == text || *end != '/') return false;
  const char *q = end + 1;
  long b = strtol(q, &end, 10);
  if (end == q || *end || b < 1 || b > 1000000 || a < 0 || a >= b) return false;
  *i = (size_t)a;
  *k = (size_t)b;
  return true;
}

/* Under mpirun? (Open MPI, MPICH/Hydra and PMIx launchers set these.) */
static long launched_ranks(void) {
  const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
  for (size_t i = 0; i < 3; i++) {
    const char *v = getenv(vars[i]);
    if (v && atol(v) > 0) return atol(v);
  }
  return 1;
}

static void default_out(const char *study, char *buf, size_t cap) {
  const char *base = strrchr(study, '/');
  base = base ? base + 1 : study;
  size_t n = strlen(base);
  if (n > 5 && strcmp(base + n - 5, ".yaml") == 0) n -= 5;
  else if (n > 4 && strcmp(base + n - 4, ".yml") == 0) n -= 4;
  snprintf(buf, cap, "%.*s-results", (int)n, base);
}

static int run(int argc, char **argv, int rank, bool mpi) {
  static const struct option longopts[] = {
      {"out", required_argument, 0, 'o'},  {"jobs", required_argument, 0, 'j'},
      {"shard", required_argument, 0, 's'}, {"merge", no_argument, 0, 'm'},
      {"resume", no_argument, 0, 'r'},     {"quiet", no_argument, 0, 'q'},
      {"case", required_argument, 0, 'c'}, {0, 0, 0, 0}};
  lv_study_run_options o = lv_study_run_options_default();
  const char *out = NULL;
  bool merge = false, quiet = rank > 0;
  long jobs = 0, case_no = -1;
  int c;
  opterr = 0;
  optind = 1;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 'o': out = optarg; break;
    case 'j':
      if (!cli_parse_int("study", "--jobs", optarg, 1, 1024, &jobs)) return CLI_BAD_INPUT;
      break;
    case 's':
      if (!parse_shard(optarg, &o.shard_index, &o.shard_count)) {
        cli_error("study", "--shard: expected I/K with 0 <= I < K, got '%s'", optarg);
        return CLI_BAD_INPUT;
      }
      break;
    case 'm': merge = true; break;
    case 'r': o.resume = true; break;
    case 'q': quiet = true; break;
    case 'c':
      if (!cli_parse_int("study", "--case", optarg, 0, LV_STUDY_MAX_CASES, &case_no))
        return CLI_BAD_INPUT;
      break;
    default:
      cli_error("study", "unknown or incomplete option '%s' (liftvib study --help)",
                argv[optind - 1]);
      return CLI_BAD_INPUT;
    }
  }
  if (optind >= argc) {
    cli_error("study", "no study file given (liftvib study --help)");
    return CLI_BAD_INPUT;
  }
  if (!merge && optind + 1 < argc) {
    cli_error("study", "more than one study file given ('%s', '%s')", argv[optind],
              argv[optind + 1]);
    return CLI_BAD_INPUT;
  }
  if (merge && (o.shard_count > 1 || o.resume || mpi)) {
    cli_error("study", "--merge runs no case: it goes without --shard, --resume and mpirun");
    return CLI_BAD_INPUT;
  }
  if (mpi && o.shard_count > 1) {
    cli_error("study", "--shard and mpirun are two ways of sharing the cases: use one");
    return CLI_BAD_INPUT;
  }
  const char *file = argv[optind];
  char dflt[4096];
  if (!out) {
    default_out(file, dflt, sizeof dflt);
    out = dflt;
  }
  lv_study *s = malloc(sizeof *s);
  if (!s) return CLI_FAIL;
  lv_error err = {0};
  lv_status st = lv_study_load(file, s, &err);
  if (st != LV_OK) {
    free(s);
    if (rank > 0) return lv_status_exit_code(st);
    return cli_report("study", st, &err) == CLI_OK ? CLI_OK : CLI_BAD_INPUT;
  }
  int rc = CLI_OK;
  if (case_no >= 0) {
    char *yaml = NULL;
    size_t len = 0;
    if ((size_t)case_no >= s->n_cases) {
      cli_error("study", "--case %ld: the study has cases 0 to %zu", case_no, s->n_cases - 1);
      rc = CLI_BAD_INPUT;
    } else if ((st = lv_study_case_yaml(s, (size_t)case_no, &yaml, &len, &err)) != LV_OK) {
      rc = cli_report("study", st, &err);
    } else if (rank == 0) {
      fwrite(yaml, 1, len, stdout);
    }
    free(yaml);
  } else if (merge) {
    st = lv_study_merge(s, out, (const char *const *)argv + optind + 1,
                        (size_t)(argc - optind - 1), &err);
    rc = cli_report("study", st, &err);
  } else {
    cli_progress ps;
    cli_progress_init(&ps, "study", quiet);
    o.out_dir = out;
    o.jobs = (size_t)jobs;
    o.mpi = mpi;
    o.progress = progress;
    o.progress_ctx = &ps;
    size_t failed = 0;
    st = lv_study_run(s, &o, &failed, &err);
    rc = rank == 0 ? cli_report("study", st, &err) : lv_status_exit_code(st);
    if (rc == CLI_OK && failed && rank == 0)
      cli_warn("study", "%zu case(s) failed: their error is the status in %s/results.csv%s",
               failed, out, o.shard_count > 1 ? " after --merge" : "");
  }
  lv_study_free(s);
  free(s);
  return rc;
}

int cmd_study(int argc, char **argv) {
  if (cli_wants_help(argc, argv)) {
    fputs(HELP, stdout);
    return CLI_OK;
  }
  long ranks = launched_ranks();
  if (ranks > 1 && !lv_study_mpi_built()) {
    cli_error("study", "started by mpirun with %ld ranks, but this liftvib is built without MPI "
                       "(every rank would run every case): rebuild with libopenmpi-dev, or use "
                       "--shard",
              ranks);
    return CLI_BAD_INPUT;
  }
  int rank = 0, size = 1;
  if (ranks > 1) {
    lv_error err = {0};
    lv_status st = lv_study_mpi_init(&argc, &argv, &rank, &size, &err);
    if (st != LV_OK) return cli_report("study", st, &err);
  }
  int rc = run(argc, argv, rank, size > 1);
  if (ranks > 1) lv_study_mpi_finalize();
  return rc;
}

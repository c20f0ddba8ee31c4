/* SIGINT / SIGTERM: record the signal; writers check it (see include/liftvib/io.h). The flag
 * is process-wide by nature: a signal is delivered to the process. */
#include <signal.h>
#include <string.h>

#include "liftvib/io.h"

static volatile sig_atomic_t received, holding;

static void on_signal(int sig) {
  if (holding) return; /* the command is finished: its outputs are being committed */
  received = sig;
  /* Nothing on disk to clean up: stop now rather than at the next write. signal() and
   * raise() are async-signal-safe. (A flag, not a signal mask: the signal may be delivered
   * to any thread, e.g. one of OpenBLAS's.) */
  if (lv_outtx_pending() == 0) {
    signal(sig, SIG_DFL);
    raise(sig);
  }
}

void lv_interrupt_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART; /* a write in progress is not failed by EINTR */
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

int lv_interrupted(void) { return (int)received; }

void lv_interrupt_clear(void) {
  received = 0;
  holding = 0;
}

int lv_interrupt_hold(void) {
  holding = 1;
  return (int)received;
}

lv_status lv_interrupt_check(const char *what, lv_error *err) {
  int sig = (int)received;
  if (!sig) return LV_OK;
  return lv_error_set(err, LV_ERR_IO, "interrupted (%s): %s not written",
                      sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal", what);
}

/* FFTW's planner is not thread-safe (only fftw_execute is): every plan liftvib creates or
 * destroys is made under this one process-wide lock, so that analyses can run on several
 * threads at once (design studies, the Python binding). Planning is FFTW_ESTIMATE, in
 * microseconds, so the lock is never held long. */
#include <pthread.h>

#include "liftvib/signal.h"

static pthread_mutex_t planner = PTHREAD_MUTEX_INITIALIZER;

void lv_signal_fft_planner_lock(void) { pthread_mutex_lock(&planner); }
void lv_signal_fft_planner_unlock(void) { pthread_mutex_unlock(&planner); }

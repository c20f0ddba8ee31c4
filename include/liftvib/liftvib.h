/* liftvib: the whole public API. */
#ifndef LIFTVIB_LIFTVIB_H
#define LIFTVIB_LIFTVIB_H

#include "liftvib/status.h"
#include "liftvib/io.h"
#include "liftvib/limits.h"
#include "liftvib/csv.h"
#include "liftvib/json.h"
#include "liftvib/plot.h"
#include "liftvib/model.h"
#include "liftvib/drive.h"
#include "liftvib/network.h"
#include "liftvib/modal.h"
#include "liftvib/plots.h"
#include "liftvib/resonance.h"
#include "liftvib/report.h"
#include "liftvib/signal.h"
#include "liftvib/identify.h"
#include "liftvib/travel.h"
#include "liftvib/galerkin.h"
#include "liftvib/weighting.h"
#include "liftvib/ride.h"
#include "liftvib/study.h"
#include "liftvib/api.h"

#endif

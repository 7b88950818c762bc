/* embree_status.h — Embree's errors and build qualities, for every file of
 * src/trace that talks to Embree (never installed). */
#ifndef DROPREF_TRACE_EMBREE_STATUS_H
#define DROPREF_TRACE_EMBREE_STATUS_H

#include <embree3/rtcore.h>

#include "tracer_internal.h"

/* A short name for an RTCError value ("invalid argument", ...). */
const char *dr_trace_embree_error_name(int code);

/* Embree's build quality for a desc value (DEFAULT = MEDIUM). */
enum RTCBuildQuality dr_trace_build_quality(dr_build_quality quality);

/* DR_ERR_BACKEND naming `what` and Embree's message when the device has an
 * error pending; DR_OK otherwise. */
dr_status dr_trace_check_embree(dr_tracer *tracer, const char *what,
                                dr_error *err);

#endif

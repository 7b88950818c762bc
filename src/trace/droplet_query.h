/* droplet_query.h — the Embree callbacks of the droplet user geometry. */
#ifndef DROPREF_TRACE_DROPLET_QUERY_H
#define DROPREF_TRACE_DROPLET_QUERY_H

#include <embree3/rtcore.h>

void dr_droplet_bounds(const struct RTCBoundsFunctionArguments *args);
void dr_droplet_intersect(const struct RTCIntersectFunctionNArguments *args);
void dr_droplet_occluded(const struct RTCOccludedFunctionNArguments *args);

#endif

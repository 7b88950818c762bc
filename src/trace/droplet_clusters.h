/* droplet_clusters.h — the Morton order in which neighbouring droplets are
 * grouped into one Embree primitive (droplet_clusters.c says why). */
#ifndef DROPREF_TRACE_DROPLET_CLUSTERS_H
#define DROPREF_TRACE_DROPLET_CLUSTERS_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_types.h"

/* The droplet indices sorted by the Morton code of their centres in the box
 * [lo, hi] (ties by index); malloc'ed, count entries; NULL when out of
 * memory. count < 2^32. */
uint32_t *dr_droplet_cluster_order(const dr_droplet *drops, size_t count, dr_vec3 lo, dr_vec3 hi);

#endif

/* render_tracer.h — the tracer of a scene (droplets and every object's
 * mesh), built the same way for every CPU backend. */
#ifndef DROPREF_RENDER_TRACER_H
#define DROPREF_RENDER_TRACER_H

#include "dropref/dr_scene.h"
#include "dropref/dr_trace.h"
#include "render_plan.h"

/* The tracer of the plan's scene; the droplets are read in place (the scene
 * outlives the render), in the BVH plan->tracer_memory asks for. Fails as
 * dr_tracer_create, the message prefixed with the scene's name. */
dr_status render_tracer_build(const render_plan *plan, dr_tracer **tracer, dr_error *err);

#endif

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

/* After a backend's rows: DR_OK when the tracer traced every query it was
 * asked, else dr_tracer_check_rays's error prefixed with the scene's name
 * and `backend` (an image with untraced rays is not an image of the scene). */
dr_status render_tracer_check(const render_plan *plan, const dr_tracer *tracer,
                              const char *backend, dr_error *err);

#endif

/* environment_check.h — what an environment image must be before either
 * backend uses it (docs/model.md §10, docs/scene.md "Environment"). */
#ifndef DROPREF_RENDER_ENVIRONMENT_CHECK_H
#define DROPREF_RENDER_ENVIRONMENT_CHECK_H

#include "dropref/dr_error.h"
#include "dropref/dr_image.h"

/* DR_OK, or DR_ERR_INVALID naming the image's path and what is wrong:
 *  - a cube face (first_face non-NULL; the face's own first_face is itself)
 *    must be square — GL's cube maps are, so the oracle refuses what GL
 *    would fail on with GL_INVALID_VALUE — and the size of first_face;
 *  - every texel channel must be finite with |v| <= DR_RADIANCE_MAX (the
 *    scene's radiance bound, dr_scene.h), so no lookup brings NaN or Inf
 *    into an image. */
dr_status render_env_check_image(const char *path, const dr_float_image *img,
                                 const dr_float_image *first_face, dr_error *err);

#endif

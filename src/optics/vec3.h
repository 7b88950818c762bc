/* vec3.h — the few vector operations and the one scalar function
 * (sqrt_one_minus_sq) of the optics core (internal): the C half of the
 * kernels' language, kernels/lang.h, where they are defined. */
#ifndef DROPREF_OPTICS_VEC3_H
#define DROPREF_OPTICS_VEC3_H

#include "kernels/lang.h"

#endif

/* layers.c — the layers a comparison knows, and channel lookup. */
#include <string.h>

#include "compare_internal.h"

/* docs/model.md §9, §11, §13: beauty, the per-term layers, the physical
 * backend's path classes, depth and normal. */
const compare_layer_def compare_layer_defs[] = {
    {"beauty", {"R", "G", "B"}, 3},
    {"front_diffuse", {"front_diffuse.R", "front_diffuse.G", "front_diffuse.B"}, 3},
    {"front_specular", {"front_specular.R", "front_specular.G", "front_specular.B"}, 3},
    {"back_diffuse", {"back_diffuse.R", "back_diffuse.G", "back_diffuse.B"}, 3},
    {"back_specular", {"back_specular.R", "back_specular.G", "back_specular.B"}, 3},
    {"env_reflection", {"env_reflection.R", "env_reflection.G", "env_reflection.B"}, 3},
    {"env_refraction", {"env_refraction.R", "env_refraction.G", "env_refraction.B"}, 3},
    {"background", {"background.R", "background.G", "background.B"}, 3},
    /* The physical backend's path classes (§13, dr_physical.h). */
    {"environment", {"environment.R", "environment.G", "environment.B"}, 3},
    {"reflected", {"reflected.R", "reflected.G", "reflected.B"}, 3},
    {"transmitted", {"transmitted.R", "transmitted.G", "transmitted.B"}, 3},
    {"internal_1", {"internal_1.R", "internal_1.G", "internal_1.B"}, 3},
    {"internal_2plus", {"internal_2plus.R", "internal_2plus.G", "internal_2plus.B"}, 3},
    {"multi_droplet", {"multi_droplet.R", "multi_droplet.G", "multi_droplet.B"}, 3},
    {"opaque_direct", {"opaque_direct.R", "opaque_direct.G", "opaque_direct.B"}, 3},
    {"opaque_indirect", {"opaque_indirect.R", "opaque_indirect.G", "opaque_indirect.B"}, 3},
    {"depth", {"depth.Z", NULL, NULL}, 1},
    {"normal", {"normal.X", "normal.Y", "normal.Z"}, 3},
};
const size_t compare_layer_def_count =
    sizeof compare_layer_defs / sizeof compare_layer_defs[0];

size_t dr_compare_known_layer_count(void) { return compare_layer_def_count; }

const char *dr_compare_known_layer_name(size_t index)
{
    return index < compare_layer_def_count ? compare_layer_defs[index].name : NULL;
}

int dr_compare_layer_is_known(const char *name)
{
    for (size_t i = 0; name && i < compare_layer_def_count; i++)
        if (strcmp(compare_layer_defs[i].name, name) == 0)
            return 1;
    return 0;
}

const float *compare_channel(const compare_image *image, const char *name)
{
    return dr_image_channel(image->image, name);
}

compare_image compare_view(const dr_image *image, const char *label, const char *fallback)
{
    compare_image view;
    view.label = label && *label ? label : fallback;
    view.width = dr_image_width(image);
    view.height = dr_image_height(image);
    view.image = image;
    return view;
}

const char *dr_compare_mask_name(dr_compare_mask mask)
{
    switch (mask) {
    case DR_COMPARE_MASK_ALL: return "all";
    case DR_COMPARE_MASK_BACKGROUND: return "background";
    case DR_COMPARE_MASK_INTERIOR: return "interior";
    case DR_COMPARE_MASK_SILHOUETTE: return "silhouette";
    default: return "?";
    }
}

int dr_compare_mask_find(const char *name)
{
    for (int m = 0; name && m < DR_COMPARE_MASK_COUNT; m++)
        if (strcmp(dr_compare_mask_name((dr_compare_mask)m), name) == 0)
            return m;
    return -1;
}

/* path_class.c — docs/model.md §13 "path classes": the rule that puts every
 * path in exactly one class (the names are physical_backend.c's). */
#include "physical_internal.h"

dr_path_class phys_classify(int droplets, int opaque, int first_visit_kind)
{
    if (droplets >= 2)
        return DR_PATH_CLASS_MULTI_DROPLET;
    if (opaque == 0) {
        if (droplets == 0)
            return DR_PATH_CLASS_ENVIRONMENT;
        switch (first_visit_kind) {
        case 0: return DR_PATH_CLASS_REFLECTED;
        case 1: return DR_PATH_CLASS_TRANSMITTED;
        case 2: return DR_PATH_CLASS_INTERNAL_1;
        default: return DR_PATH_CLASS_INTERNAL_2PLUS;
        }
    }
    return opaque == 1 && droplets == 0 ? DR_PATH_CLASS_OPAQUE_DIRECT
                                        : DR_PATH_CLASS_OPAQUE_INDIRECT;
}

/* splitmix64's finaliser. */
static uint64_t mix64(uint64_t x)
{
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

phys_rng phys_rng_make(uint64_t seed, uint64_t pixel, uint64_t sample)
{
    phys_rng r;
    r.key = mix64(mix64(mix64(seed ^ 0xD1B54A32D192ED03ull) + pixel) ^ (sample * 0x9E3779B97F4A7C15ull));
    r.counter = 0;
    return r;
}

double phys_rng_next(phys_rng *rng)
{
    uint64_t bits = mix64(rng->key + 0x9E3779B97F4A7C15ull * ++rng->counter);
    return (double)(bits >> 11) * 0x1.0p-53;
}

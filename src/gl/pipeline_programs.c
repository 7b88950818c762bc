/* pipeline_programs.c — the programs of one scene: each stage assembled
 * from the embedded files with the scene's permutation defines, so an
 * effect that is off is not compiled (docs/model.md §8, §12). */
#include <stdio.h>
#include <string.h>

#include "dropref/dr_scene.h"
#include "pipeline_internal.h"
#include "pipeline_permutations.h"

enum { MAX_DEFINES = 24, DEFINE_TEXT = 32 };

typedef struct define_list {
    char text[MAX_DEFINES][DEFINE_TEXT];
    const char *ptr[MAX_DEFINES];
    int count;
} define_list;

static void add_define(define_list *d, const char *text)
{
    if (d->count == MAX_DEFINES)
        return; /* defensive: the lists below are shorter */
    snprintf(d->text[d->count], DEFINE_TEXT, "%s", text);
    d->ptr[d->count] = d->text[d->count];
    d->count++;
}

/* The pipeline permutations by name (pipeline_permutations.h): a define
 * outside the table does not compile. */
typedef enum permutation_id {
#define PERMUTATION_ID(NAME, values) NAME##_ID,
    PL_PERMUTATION_TABLE(PERMUTATION_ID)
#undef PERMUTATION_ID
    PERMUTATION_COUNT
} permutation_id;

static const char *const permutation_names[PERMUTATION_COUNT] = {
#define PERMUTATION_NAME(NAME, values) #NAME,
    PL_PERMUTATION_TABLE(PERMUTATION_NAME)
#undef PERMUTATION_NAME
};

/* The effect defines (DR_EFFECT_TABLE of dr_tables.h: the generated
 * tables.glsl defaults each to 0) and the scene's pipeline permutations
 * (pipeline_permutations.h). */
static void base_defines(const pl_permutation *perm, define_list *d)
{
    static const struct {
        uint32_t bit;
        const char *name;
    } effects[] = {
#define EFFECT_DEFINE(NAME, key, bit) {DR_EFFECT_##NAME, "DR_EFFECT_" #NAME},
        DR_EFFECT_TABLE(EFFECT_DEFINE)
#undef EFFECT_DEFINE
    };
    memset(d, 0, sizeof *d);
    for (size_t i = 0; i < sizeof effects / sizeof effects[0]; i++)
        if (perm->effects & effects[i].bit)
            add_define(d, effects[i].name);
    if (perm->ortho)
        add_define(d, permutation_names[PL_CAMERA_ORTHO_ID]);
    if (perm->pole_axis)
        add_define(d, permutation_names[PL_POLE_AXIS_ID]);
    char env[DEFINE_TEXT];
    snprintf(env, sizeof env, "%s=%d", permutation_names[PL_ENV_ID], perm->env_type);
    add_define(d, env);
}

static const char *const uniform_names[PL_UNIFORM_COUNT] = {
    [PL_U_VIEW_PROJ] = "u_view_proj",
    [PL_U_VIEWPORT] = "u_viewport",
    [PL_U_SAMPLE_OFFSET] = "u_sample_offset",
    [PL_U_EYE] = "u_eye",
    [PL_U_CAM_SIDE] = "u_cam_side",
    [PL_U_CAM_UP] = "u_cam_up",
    [PL_U_CAM_FORWARD] = "u_cam_forward",
    [PL_U_PROJ_SCALE] = "u_proj_scale",
    [PL_U_NEAR] = "u_near",
    [PL_U_FAR] = "u_far",
    [PL_U_ENV_COLOR] = "u_env_color",
    [PL_U_ENV_CUBE] = "u_env_cube",
    [PL_U_ENV_LATLONG] = "u_env_latlong",
    [PL_U_SKY_ZENITH] = "u_sky_zenith",
    [PL_U_SKY_HORIZON] = "u_sky_horizon",
    [PL_U_SKY_GROUND] = "u_sky_ground",
    [PL_U_SKY_HAS_SUN] = "u_sky_has_sun",
    [PL_U_SKY_SUN_DIRECTION] = "u_sky_sun_direction",
    [PL_U_SKY_SUN_COS] = "u_sky_sun_cos",
    [PL_U_SKY_SUN_RADIANCE] = "u_sky_sun_radiance",
    [PL_U_LIGHT_DIR] = "u_light_dir",
    [PL_U_LIGHT_RGB] = "u_light_rgb",
    [PL_U_N] = "u_n",
    [PL_U_ABSORPTION] = "u_absorption",
    [PL_U_DIFFUSE] = "u_diffuse",
    [PL_U_ROUGHNESS] = "u_roughness",
    [PL_U_SPECULAR_WEIGHT] = "u_specular_weight",
    [PL_U_ENTRY_ITERATIONS] = "u_entry_iterations",
    [PL_U_LOD_DP] = "u_lod_dp",
    [PL_U_LOD_CAP] = "u_lod_cap",
    [PL_U_FRUSTUM] = "u_frustum",
    [PL_U_FOOTPRINT_LIMIT] = "u_footprint_limit",
    [PL_U_OPAQUE_DEPTH] = "u_opaque_depth",
    [PL_U_LAYER_DEPTH] = "u_layer_depth",
    [PL_U_PREV_DEPTH] = "u_prev_depth",
    [PL_U_LAYER_ID] = "u_layer_id",
    [PL_U_ALBEDO] = "u_albedo",
};

/* Builds a program from stage files (NULL entries skipped) and looks up its
 * uniforms. A stage whose file is "*hook*" takes its text from the geometry
 * hook instead. */
static dr_status build(const char *const *files, int file_count, const define_list *d,
                       const char *const *tf, int tf_count, const char *hook_source,
                       pl_program *program, dr_error *err)
{
    gl_stage_source stages[GLSH_MAX_STAGES];
    int n = 0;
    for (int i = 0; i < file_count; i++) {
        if (!files[i])
            continue;
        dr_status st;
        if (strcmp(files[i], "*hook*") == 0) {
            /* common + optics + pipeline.glsl + the hook's vertex stage */
            if ((st = gl_stage_from_file(GL_VERTEX_SHADER, "droplet.vert", &stages[n], err)) != DR_OK)
                return st;
            stages[n].parts[stages[n].part_count - 1].name = "geometry hook vertex stage";
            stages[n].parts[stages[n].part_count - 1].text = hook_source;
            stages[n].name = "geometry hook vertex stage";
        } else if ((st = gl_stage_from_file(0, files[i], &stages[n], err)) != DR_OK) {
            return st;
        }
        n++;
    }
    gl_program_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.stages = stages;
    desc.stage_count = n;
    desc.defines = d->ptr;
    desc.define_count = d->count;
    desc.tf_varyings = tf;
    desc.tf_varying_count = tf_count;
    desc.tf_buffer_mode = GL_INTERLEAVED_ATTRIBS;
    dr_status st = gl_program_build_desc(&desc, &program->id, err);
    if (st != DR_OK)
        return st;
    for (int u = 0; u < PL_UNIFORM_COUNT; u++)
        program->loc[u] = glGetUniformLocation(program->id, uniform_names[u]);
    return DR_OK;
}

/* d->ptr points into d->text; a copied list needs its pointers renewed. */
static void renew_pointers(define_list *d)
{
    for (int i = 0; i < d->count; i++)
        d->ptr[i] = d->text[i];
}

dr_status pl_programs_build(const pl_permutation *perm, const pl_program_needs *needs,
                            const pl_geometry_hook *hook, pl_programs *out, dr_error *err)
{
    memset(out, 0, sizeof *out);
    define_list base, d;
    base_defines(perm, &base);
    static const char *const record_tf[] = {"cull_sphere", "cull_id"};
    static const char *const probe_tf[] = {"probe_level", "probe_bound_holds"};
    dr_status st;

    const char *bg[] = {"background.vert", "background.frag"};
    if ((st = build(bg, 2, &base, NULL, 0, NULL, &out->background, err)) != DR_OK)
        goto fail;
    const char *op[] = {"opaque.vert", "opaque.frag"};
    if ((st = build(op, 2, &base, NULL, 0, NULL, &out->opaque, err)) != DR_OK)
        goto fail;

    const char *cull[] = {"cull.vert", "cull.geom"};
    if (needs->cull) {
        d = base;
        if (perm->lod_cull)
            add_define(&d, permutation_names[PL_LOD_CULL_ID]);
        renew_pointers(&d);
        if ((st = build(cull, 2, &d, record_tf, 2, NULL, &out->cull, err)) != DR_OK)
            goto fail;
    }
    if (needs->cascade) {
        d = base;
        add_define(&d, permutation_names[PL_CASCADE_ID]);
        renew_pointers(&d);
        if ((st = build(cull, 2, &d, record_tf, 2, NULL, &out->cascade, err)) != DR_OK)
            goto fail;
    }
    const char *probe[] = {"lod_probe.vert"};
    if ((st = build(probe, 1, &base, probe_tf, 2, NULL, &out->probe, err)) != DR_OK)
        goto fail;

    const char *tess[] = {"droplet.vert", "droplet.tesc", "droplet.tese", "droplet.frag"};
    const char *impostor[] = {"droplet.vert", NULL, "impostor.geom", "droplet.frag"};
    const char *hooked[] = {"*hook*", NULL, NULL, "droplet.frag"};
    const char *const *draw = hook ? hooked : perm->impostor ? impostor : tess;
    const char *hook_source = hook ? hook->vertex_source : NULL;
    d = base;
    if (perm->impostor && !hook)
        add_define(&d, permutation_names[PL_IMPOSTOR_ID]);
    else if (perm->exact_normal)
        add_define(&d, permutation_names[PL_EXACT_NORMAL_ID]);
    renew_pointers(&d);
    if ((st = build(draw, 4, &d, NULL, 0, hook_source, &out->draw_first, err)) != DR_OK)
        goto fail;
    add_define(&d, permutation_names[PL_PEEL_ID]);
    renew_pointers(&d);
    if (needs->peel && (st = build(draw, 4, &d, NULL, 0, hook_source, &out->draw_peel, err)) != DR_OK)
        goto fail;
    add_define(&d, permutation_names[PL_COUNT_ONLY_ID]);
    renew_pointers(&d);
    if (needs->count && (st = build(draw, 4, &d, NULL, 0, hook_source, &out->draw_count, err)) != DR_OK)
        goto fail;
    return DR_OK;
fail:
    pl_programs_release(out);
    return st;
}

void pl_programs_release(pl_programs *p)
{
    pl_program *all[] = {&p->background, &p->opaque, &p->cull, &p->cascade,
                         &p->probe, &p->draw_first, &p->draw_peel, &p->draw_count};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (all[i]->id) {
            glDeleteProgram(all[i]->id);
            all[i]->id = 0;
        }
}

/* pipeline_programs.c — the programs of one scene: each stage assembled
 * from the embedded files with the scene's permutation defines, so an
 * effect that is off is not compiled (docs/model.md §8, §12). */
#include <stdio.h>
#include <string.h>

#include "dropref/dr_scene.h"
#include "pipeline_internal.h"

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

static void base_defines(const pl_permutation *perm, define_list *d)
{
    static const struct {
        uint32_t bit;
        const char *name;
    } effects[] = {
        {DR_EFFECT_FRONT_DIFFUSE, "DR_EFFECT_FRONT_DIFFUSE"},
        {DR_EFFECT_FRONT_SPECULAR, "DR_EFFECT_FRONT_SPECULAR"},
        {DR_EFFECT_BACK_DIFFUSE, "DR_EFFECT_BACK_DIFFUSE"},
        {DR_EFFECT_BACK_SPECULAR, "DR_EFFECT_BACK_SPECULAR"},
        {DR_EFFECT_LIGHT_REFRACTION, "DR_EFFECT_LIGHT_REFRACTION"},
        {DR_EFFECT_FRESNEL, "DR_EFFECT_FRESNEL"},
        {DR_EFFECT_ABSORPTION, "DR_EFFECT_ABSORPTION"},
        {DR_EFFECT_ENV_REFLECTION, "DR_EFFECT_ENV_REFLECTION"},
        {DR_EFFECT_ENV_REFRACTION, "DR_EFFECT_ENV_REFRACTION"},
    };
    memset(d, 0, sizeof *d);
    for (size_t i = 0; i < sizeof effects / sizeof effects[0]; i++)
        if (perm->effects & effects[i].bit)
            add_define(d, effects[i].name);
    if (perm->ortho)
        add_define(d, "PL_CAMERA_ORTHO");
    if (perm->pole_axis)
        add_define(d, "PL_POLE_AXIS");
    char env[DEFINE_TEXT];
    snprintf(env, sizeof env, "PL_ENV=%d", perm->env_type);
    add_define(d, env);
}

/* Builds a program from stage files (NULL entries skipped). A stage whose
 * file is "*hook*" takes its text from the geometry hook instead. */
static dr_status build(const char *const *files, int file_count, const define_list *d,
                       const char *const *tf, int tf_count, const char *hook_source,
                       GLuint *program, dr_error *err)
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
    return gl_program_build_desc(&desc, program, err);
}

dr_status pl_programs_build(const pl_permutation *perm, const pl_geometry_hook *hook,
                            pl_programs *out, dr_error *err)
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
    d = base;
    if (perm->lod_cull)
        add_define(&d, "PL_LOD_CULL");
    for (int i = 0; i < d.count; i++)
        d.ptr[i] = d.text[i];
    if ((st = build(cull, 2, &d, record_tf, 2, NULL, &out->cull, err)) != DR_OK)
        goto fail;
    d = base;
    add_define(&d, "PL_CASCADE");
    for (int i = 0; i < d.count; i++)
        d.ptr[i] = d.text[i];
    if ((st = build(cull, 2, &d, record_tf, 2, NULL, &out->cascade, err)) != DR_OK)
        goto fail;
    const char *probe[] = {"lod_probe.vert"};
    if ((st = build(probe, 1, &base, probe_tf, 2, NULL, &out->probe, err)) != DR_OK)
        goto fail;

    const char *tess[] = {"droplet.vert", "droplet.tesc", "droplet.tese", "droplet.frag"};
    const char *hooked[] = {"*hook*", NULL, NULL, "droplet.frag"};
    const char *const *draw = hook ? hooked : tess;
    const char *hook_source = hook ? hook->vertex_source : NULL;
    d = base;
    if (perm->exact_normal)
        add_define(&d, "PL_EXACT_NORMAL");
    for (int i = 0; i < d.count; i++)
        d.ptr[i] = d.text[i];
    if ((st = build(draw, 4, &d, NULL, 0, hook_source, &out->draw_first, err)) != DR_OK)
        goto fail;
    add_define(&d, "PL_PEEL");
    for (int i = 0; i < d.count; i++)
        d.ptr[i] = d.text[i];
    if ((st = build(draw, 4, &d, NULL, 0, hook_source, &out->draw_peel, err)) != DR_OK)
        goto fail;
    add_define(&d, "PL_COUNT_ONLY");
    for (int i = 0; i < d.count; i++)
        d.ptr[i] = d.text[i];
    if ((st = build(draw, 4, &d, NULL, 0, hook_source, &out->draw_count, err)) != DR_OK)
        goto fail;
    return DR_OK;
fail:
    pl_programs_release(out);
    return st;
}

void pl_programs_release(pl_programs *p)
{
    GLuint *all[] = {&p->background, &p->opaque, &p->cull, &p->cascade,
                     &p->probe, &p->draw_first, &p->draw_peel, &p->draw_count};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (*all[i]) {
            glDeleteProgram(*all[i]);
            *all[i] = 0;
        }
}

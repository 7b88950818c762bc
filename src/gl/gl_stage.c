/* gl_stage.c — one shader stage's parts, looked up among the embedded
 * sources (gl_shader_sources.h): the core parts every stage starts with
 * (tables.glsl, common.glsl, the optics kernels, optics.glsl), the
 * libraries the stage file names, the stage file. */
#include <ctype.h>
#include <string.h>

#include "gl_shader.h"
#include "gl_shader_sources.h"

_Static_assert(GL_CORE_PART_COUNT + 1 <= GLSH_MAX_PARTS,
               "the core parts and a stage file fit a gl_stage_source");

GLenum gl_stage_for_file(const char *file_name)
{
    static const struct { const char *suffix; GLenum stage; } table[] = {
        {".vert", GL_VERTEX_SHADER},          {".tesc", GL_TESS_CONTROL_SHADER},
        {".tese", GL_TESS_EVALUATION_SHADER}, {".geom", GL_GEOMETRY_SHADER},
        {".frag", GL_FRAGMENT_SHADER},        {".comp", GL_COMPUTE_SHADER},
    };
    const char *dot = file_name ? strrchr(file_name, '.') : NULL;
    if (!dot)
        return 0;
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(dot, table[i].suffix) == 0)
            return table[i].stage;
    return 0;
}

const char *gl_stage_label(const gl_stage_source *s)
{
    if (s->name)
        return s->name;
    if (s->part_count > 0 && s->parts[s->part_count - 1].name)
        return s->parts[s->part_count - 1].name;
    return "(unnamed stage)";
}

/* Writes "#define NAME 1" or, for "NAME=VALUE", "#define NAME VALUE". */

static dr_status embedded_part(const char *file, gl_source_part *out, dr_error *err)
{
    const char *text = gl_shader_source_find(file);
    if (!text)
        return dr_error_set(err, DR_ERR_INVALID,
                            "shader file %s is not among the embedded sources (src/gl/shaders, "
                            "listed in src/gl/meson.build)", file ? file : "(null)");
    out->name = file;
    out->text = text;
    return DR_OK;
}

/* A stage file may name the extra libraries it needs on one line,
 *     // @libraries: environment.glsl other.glsl
 * which go between the core parts and the stage, in that order (the build-time
 * check in embed_shaders.py reads the same line). */
static dr_status insert_declared_libraries(gl_stage_source *stage, dr_error *err)
{
    static const char marker[] = "@libraries:";
    const char *text = stage->parts[stage->part_count - 1].text;
    const char *line = text;
    while (line && *line) {
        const char *eol = strchr(line, '\n');
        const char *end = eol ? eol : line + strlen(line);
        const char *p = line;
        while (p < end && (*p == ' ' || *p == '\t'))
            p++;
        if (end - p > 2 && p[0] == '/' && p[1] == '/') {
            p += 2;
            while (p < end && (*p == ' ' || *p == '\t'))
                p++;
            if ((size_t)(end - p) >= sizeof marker - 1 &&
                strncmp(p, marker, sizeof marker - 1) == 0) {
                p += sizeof marker - 1;
                while (p < end) {
                    while (p < end && isspace((unsigned char)*p))
                        p++;
                    const char *q = p;
                    while (q < end && !isspace((unsigned char)*q))
                        q++;
                    if (q == p)
                        break;
                    const char *name = NULL;
                    for (int i = 0; i < gl_shader_source_count; i++)
                        if (strlen(gl_shader_sources[i].name) == (size_t)(q - p) &&
                            strncmp(gl_shader_sources[i].name, p, (size_t)(q - p)) == 0)
                            name = gl_shader_sources[i].name;
                    if (!name)
                        return dr_error_set(err, DR_ERR_INVALID,
                                            "shader %s: @libraries names %.*s, which is not "
                                            "embedded", gl_stage_label(stage), (int)(q - p), p);
                    dr_status st = gl_stage_insert_library(stage, name, err);
                    if (st != DR_OK)
                        return st;
                    p = q;
                }
                return DR_OK; /* one such line per file */
            }
        }
        line = eol ? eol + 1 : NULL;
    }
    return DR_OK;
}

dr_status gl_stage_from_text(GLenum stage, const char *name, const char *text,
                             gl_stage_source *out, dr_error *err)
{
    if (!out || !name || !text)
        return dr_error_set(err, DR_ERR_INVALID, "gl_stage_from_text: NULL argument");
    memset(out, 0, sizeof *out);
    out->stage = stage ? stage : gl_stage_for_file(name);
    if (!out->stage)
        return dr_error_set(err, DR_ERR_INVALID,
                            "shader file %s: no stage given and the suffix is not one of "
                            ".vert .tesc .tese .geom .frag .comp", name);
    out->name = name;
    for (int i = 0; i < GL_CORE_PART_COUNT; i++) {
        dr_status st = embedded_part(gl_core_parts[i], &out->parts[i], err);
        if (st != DR_OK)
            return st;
    }
    out->parts[GL_CORE_PART_COUNT].name = name;
    out->parts[GL_CORE_PART_COUNT].text = text;
    out->part_count = GL_CORE_PART_COUNT + 1;
    return insert_declared_libraries(out, err);
}

dr_status gl_stage_from_file(GLenum stage, const char *stage_file, gl_stage_source *out,
                             dr_error *err)
{
    if (!out || !stage_file)
        return dr_error_set(err, DR_ERR_INVALID, "gl_stage_from_file: NULL argument");
    gl_source_part part = {NULL, NULL};
    dr_status st = embedded_part(stage_file, &part, err);
    if (st != DR_OK) {
        memset(out, 0, sizeof *out);
        return st;
    }
    return gl_stage_from_text(stage, part.name, part.text, out, err);
}

dr_status gl_stage_insert_library(gl_stage_source *stage, const char *library_file,
                                  dr_error *err)
{
    if (!stage || stage->part_count < 1)
        return dr_error_set(err, DR_ERR_INVALID, "gl_stage_insert_library: empty stage");
    if (stage->part_count >= GLSH_MAX_PARTS)
        return dr_error_set(err, DR_ERR_INVALID, "shader %s: more than %d parts",
                            gl_stage_label(stage), (int)GLSH_MAX_PARTS);
    gl_source_part part;
    dr_status st = embedded_part(library_file, &part, err);
    if (st != DR_OK)
        return st;
    stage->parts[stage->part_count] = stage->parts[stage->part_count - 1];
    stage->parts[stage->part_count - 1] = part;
    stage->part_count++;
    return DR_OK;
}

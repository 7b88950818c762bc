/* gl_shader.c — assembling, compiling and linking GLSL stages, with compiler
 * messages mapped back to the embedded files they came from. */
#include "gl_shader.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_context.h"

/* The GLSL version of the current context: GL 3.3 and later share their
 * version number with GLSL (4.0 → 400); earlier ones map by table. */
static int context_glsl_version(void)
{
    int gl = epoxy_gl_version();
    if (gl >= 33)
        return gl * 10;
    return gl >= 32 ? 150 : gl >= 31 ? 140 : 130;
}

const char *gl_stage_name(GLenum stage)
{
    switch (stage) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_TESS_CONTROL_SHADER: return "tessellation control";
    case GL_TESS_EVALUATION_SHADER: return "tessellation evaluation";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_FRAGMENT_SHADER: return "fragment";
    case GL_COMPUTE_SHADER: return "compute";
    default: return "unknown stage";
    }
}

static size_t format_define(char *dst, size_t room, const char *define)
{
    const char *eq = strchr(define, '=');
    int w = eq ? snprintf(dst, room, "#define %.*s %s\n", (int)(eq - define), define, eq + 1)
               : snprintf(dst, room, "#define %s 1\n", define);
    return w > 0 ? (size_t)w : 0;
}

static int count_lines(const char *text)
{
    int n = 0;
    for (; *text; text++)
        n += *text == '\n';
    return n;
}

/* Builds the stage text; first_line[i] receives the line number (in the
 * assembled text, from 1) of part i's first line. */
static char *assemble(const gl_stage_source *stage, int glsl_version, const char *const *defines,
                      int define_count, int *first_line)
{
    char version_line[32];
    int vw = snprintf(version_line, sizeof version_line, "#version %d core\n", glsl_version);
    size_t used = vw > 0 ? (size_t)vw : 0;
    size_t size = used + 2;
    for (int i = 0; i < define_count; i++)
        size += strlen(defines[i]) + 16;
    for (int i = 0; i < stage->part_count; i++)
        size += strlen(stage->parts[i].text ? stage->parts[i].text : "") + 32;
    char *text = malloc(size);
    if (!text)
        return NULL;
    memcpy(text, version_line, used);
    for (int i = 0; i < define_count; i++)
        used += format_define(text + used, size - used, defines[i]);
    int line = 1 + define_count; /* lines written so far */
    for (int i = 0; i < stage->part_count; i++) {
        const char *part = stage->parts[i].text ? stage->parts[i].text : "";
        /* The marker keeps the natural numbering (the next line is line + 2)
         * and sets the source string number to i + 1 (0 is the preamble).
         * Mesa reports every message with source 0, so locations are mapped
         * back through these line offsets, not through the source number. */
        int w = snprintf(text + used, size - used, "#line %d %d\n", line + 2, i + 1);
        used += w > 0 ? (size_t)w : 0;
        line++;
        if (first_line)
            first_line[i] = line + 1;
        size_t len = strlen(part);
        memcpy(text + used, part, len);
        used += len;
        if (len == 0 || part[len - 1] != '\n')
            text[used++] = '\n';
        line += count_lines(part) + (len == 0 || part[len - 1] != '\n');
    }
    text[used] = '\0';
    return text;
}

char *gl_stage_assemble(const gl_stage_source *stage, int glsl_version,
                        const char *const *defines, int define_count)
{
    return assemble(stage, glsl_version ? glsl_version : context_glsl_version(), defines,
                    define_count, NULL);
}

static int parse_uint(const char **p, long *value)
{
    if (!isdigit((unsigned char)**p))
        return 0;
    char *end;
    *value = strtol(*p, &end, 10);
    *p = end;
    return 1;
}

/* Recognises a location at *p in the log dialects we meet:
 *   Mesa       "2:17(5): ..."
 *   NVIDIA     "2(17) : ..."
 *   glslang    "2:17: ..."
 * and returns the characters consumed (0 if none). */
static size_t parse_location(const char *p, long *source, long *line, long *col)
{
    const char *q = p;
    *col = -1;
    if (!parse_uint(&q, source))
        return 0;
    if (*q == ':') {
        q++;
        if (!parse_uint(&q, line))
            return 0;
        if (*q == '(') {
            q++;
            if (!parse_uint(&q, col) || *q != ')')
                return 0;
            q++;
        }
        return (size_t)(q - p);
    }
    if (*q == '(') {
        q++;
        if (!parse_uint(&q, line) || *q != ')')
            return 0;
        q++;
        return (size_t)(q - p);
    }
    return 0;
}

/* The file and its own line for a line of the assembled text. */
static const char *locate(const gl_stage_source *s, const int *first_line, long line,
                          long *local)
{
    for (int i = s->part_count - 1; i >= 0; i--)
        if (line >= first_line[i]) {
            *local = line - first_line[i] + 1;
            return s->parts[i].name ? s->parts[i].name : "<unnamed part>";
        }
    *local = line;
    return "<version and defines>";
}

/* Rewrites every "N:L(C)" at the start of a log line (after an optional
 * "ERROR: "/"WARNING: ") into "file:line:C", L being a line of the assembled
 * text. *first receives the first location found ("optics.glsl:17").
 * Returns a malloc'ed string. */
static char *map_log(const gl_stage_source *s, const int *first_line, const char *log,
                     char *first, size_t first_size)
{
    size_t cap = strlen(log) * 2 + 256, used = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    first[0] = '\0';
    const char *p = log;
    while (*p) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        const char *q = p;
        static const char *prefixes[] = {"ERROR: ", "WARNING: ", "error: ", "warning: "};
        for (size_t i = 0; i < sizeof prefixes / sizeof prefixes[0]; i++)
            if (strncmp(q, prefixes[i], strlen(prefixes[i])) == 0)
                q += strlen(prefixes[i]);
        long source, line, col;
        size_t loc = parse_location(q, &source, &line, &col);
        char mapped[320];
        int w = 0;
        if (loc) {
            long local;
            const char *file = locate(s, first_line, line, &local);
            (void)source;
            w = col >= 0 ? snprintf(mapped, sizeof mapped, "%s:%ld:%ld", file, local, col)
                         : snprintf(mapped, sizeof mapped, "%s:%ld", file, local);
            if (!first[0])
                snprintf(first, first_size, "%s:%ld", file, local);
        }
        if (w < 0 || (size_t)w >= sizeof mapped)
            w = 0;
        size_t need = len + (size_t)w + 2;
        if (used + need >= cap) {
            cap = (used + need) * 2;
            char *grown = realloc(out, cap);
            if (!grown) {
                free(out);
                return NULL;
            }
            out = grown;
        }
        if (loc && w > 0) {
            size_t head = (size_t)(q - p);
            memcpy(out + used, p, head);
            used += head;
            memcpy(out + used, mapped, (size_t)w);
            used += (size_t)w;
            size_t rest = len - head - loc;
            memcpy(out + used, q + loc, rest);
            used += rest;
        } else {
            memcpy(out + used, p, len);
            used += len;
        }
        if (eol)
            out[used++] = '\n';
        p = eol ? eol + 1 : p + len;
    }
    /* Drop trailing newlines: the log is quoted inside one message. */
    while (used > 0 && (out[used - 1] == '\n' || out[used - 1] == '\r'))
        used--;
    out[used] = '\0';
    return out;
}

static char *shader_log(GLuint shader)
{
    GLint len = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
    char *log = malloc(len > 0 ? (size_t)len + 1 : 1);
    if (!log)
        return NULL;
    log[0] = '\0';
    if (len > 0)
        glGetShaderInfoLog(shader, len, NULL, log);
    return log;
}

static char *program_log(GLuint program)
{
    GLint len = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
    char *log = malloc(len > 0 ? (size_t)len + 1 : 1);
    if (!log)
        return NULL;
    log[0] = '\0';
    if (len > 0)
        glGetProgramInfoLog(program, len, NULL, log);
    return log;
}

static dr_status compile_stage(const gl_stage_source *s, int glsl_version, const char *const *defines,
                               int define_count, GLuint *shader, dr_error *err)
{
    const char *label = gl_stage_label(s);
    if (s->part_count < 1 || s->part_count > GLSH_MAX_PARTS)
        return dr_error_set(err, DR_ERR_INVALID, "shader %s: part_count %d outside 1..%d",
                            label, s->part_count, (int)GLSH_MAX_PARTS);
    for (int i = 0; i < s->part_count; i++)
        if (!s->parts[i].text)
            return dr_error_set(err, DR_ERR_INVALID, "shader %s: part %d (%s) has no text",
                                label, i + 1, s->parts[i].name ? s->parts[i].name : "unnamed");
    int first_line[GLSH_MAX_PARTS];
    char *text = assemble(s, glsl_version, defines, define_count, first_line);
    if (!text)
        return dr_error_set(err, DR_ERR_NOMEM, "shader %s: out of memory", label);
    GLuint sh = glCreateShader(s->stage);
    if (sh == 0) {
        free(text);
        return dr_error_set(err, DR_ERR_BACKEND,
                            "shader %s: glCreateShader(%s, 0x%04x) failed (stage unsupported?)",
                            label, gl_stage_name(s->stage), (unsigned)s->stage);
    }
    const GLchar *sources[1] = {text};
    glShaderSource(sh, 1, sources, NULL);
    glCompileShader(sh);
    free(text);
    GLint ok = GL_FALSE;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char *raw = shader_log(sh);
        char first[320];
        char *mapped = raw ? map_log(s, first_line, raw, first, sizeof first) : NULL;
        dr_error_set(err, DR_ERR_BACKEND,
                     "shader %s (%s stage, #version %d core) failed to compile at %s:\n%s", label,
                     gl_stage_name(s->stage), glsl_version, first[0] && mapped ? first : "(no location)",
                     mapped ? mapped : (raw ? raw : "(no log)"));
        free(mapped);
        free(raw);
        glDeleteShader(sh);
        return DR_ERR_BACKEND;
    }
    *shader = sh;
    return DR_OK;
}

dr_status gl_program_build_desc(const gl_program_desc *desc, GLuint *program, dr_error *err)
{
    if (!desc || !program || !desc->stages)
        return dr_error_set(err, DR_ERR_INVALID, "gl_program_build: desc, stages and program must not be NULL");
    *program = 0;
    if (desc->stage_count < 1 || desc->stage_count > GLSH_MAX_STAGES)
        return dr_error_set(err, DR_ERR_INVALID, "gl_program_build: stage_count %d outside 1..%d",
                            desc->stage_count, (int)GLSH_MAX_STAGES);
    if (desc->define_count > 0 && !desc->defines)
        return dr_error_set(err, DR_ERR_INVALID, "gl_program_build: define_count > 0 with no defines");
    /* The stage names, for link messages: "droplet.vert, droplet.frag". */
    char names[512] = "";
    size_t used = 0;
    for (int i = 0; i < desc->stage_count; i++) {
        int w = snprintf(names + used, sizeof names - used, "%s%s", i ? ", " : "",
                         gl_stage_label(&desc->stages[i]));
        if (w > 0 && (size_t)w < sizeof names - used)
            used += (size_t)w;
    }
    int glsl_version = desc->glsl_version ? desc->glsl_version : context_glsl_version();
    GLuint shaders[GLSH_MAX_STAGES] = {0};
    dr_status st = DR_OK;
    int built = 0;
    for (; built < desc->stage_count; built++) {
        st = compile_stage(&desc->stages[built], glsl_version, desc->defines, desc->define_count,
                           &shaders[built], err);
        if (st != DR_OK)
            break;
    }
    GLuint prog = 0;
    if (st == DR_OK) {
        prog = glCreateProgram();
        for (int i = 0; i < built; i++)
            glAttachShader(prog, shaders[i]);
        if (desc->tf_varying_count > 0) {
            GLenum mode = desc->tf_buffer_mode ? desc->tf_buffer_mode : GL_INTERLEAVED_ATTRIBS;
            glTransformFeedbackVaryings(prog, desc->tf_varying_count, desc->tf_varyings, mode);
        }
        glLinkProgram(prog);
        GLint ok = GL_FALSE;
        glGetProgramiv(prog, GL_LINK_STATUS, &ok);
        if (!ok) {
            char *raw = program_log(prog);
            dr_error_set(err, DR_ERR_BACKEND, "program [%s] failed to link:\n%s", names,
                         raw && raw[0] ? raw : "(no log)");
            free(raw);
            st = DR_ERR_BACKEND;
        }
        for (int i = 0; i < built; i++)
            glDetachShader(prog, shaders[i]);
    }
    for (int i = 0; i < built; i++)
        glDeleteShader(shaders[i]);
    if (st == DR_OK) {
        char where[600];
        snprintf(where, sizeof where, "linking program [%s]", names);
        st = gl_check(where, err);
    }
    if (st != DR_OK) {
        if (prog)
            glDeleteProgram(prog);
        return st;
    }
    *program = prog;
    return DR_OK;
}

dr_status gl_program_build(const gl_stage_source *stages, int count,
                           const char *const *defines, int define_count,
                           GLuint *program, dr_error *err)
{
    gl_program_desc desc = {0};
    desc.stages = stages;
    desc.stage_count = count;
    desc.defines = defines;
    desc.define_count = define_count;
    return gl_program_build_desc(&desc, program, err);
}

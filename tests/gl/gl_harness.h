/* gl_harness.h — running one GLSL function on a batch of float records in a
 * compute shader, and the error statistics of the results against the C
 * oracle (test_gl_optics.c, test_gl_entry.c, test_gl_lod.c, test_gl_pipeline_*.c). A record is
 * IN_STRIDE floats in, OUT_STRIDE floats out; the harness shader reads
 * inputs[], writes outputs[] and picks the function by u_function. */
#ifndef DROPREF_GL_HARNESS_H
#define DROPREF_GL_HARNESS_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <epoxy/gl.h>

#include "dropref/dr_optics.h"
#include "dropref/dr_tables.h"
#include "dropref/dr_types.h"
#include "gl_context.h"
#include "harness.h"

enum { IN_STRIDE = 16, OUT_STRIDE = 64 };

/* ---- batches of float records ------------------------------------------ */

typedef struct batch {
    float *in;
    float *out;
    int count, cap;
} batch;

static inline float *batch_add(batch *b)
{
    if (b->count == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 1024;
        b->in = realloc(b->in, (size_t)b->cap * IN_STRIDE * sizeof(float));
        if (!b->in) {
            printf("out of memory\n");
            exit(1);
        }
    }
    float *rec = b->in + (size_t)b->count * IN_STRIDE;
    memset(rec, 0, IN_STRIDE * sizeof(float));
    b->count++;
    return rec;
}

static inline void batch_free(batch *b)
{
    free(b->in);
    free(b->out);
    memset(b, 0, sizeof *b);
}

static inline const float *rec_in(const batch *b, int i) { return b->in + (size_t)i * IN_STRIDE; }
static inline const float *rec_out(const batch *b, int i) { return b->out + (size_t)i * OUT_STRIDE; }

/* Runs the harness function on every record of b and reads the results. */
static inline int run_batch(GLuint program, int function, batch *b)
{
    GLuint buffers[2];
    size_t in_size = (size_t)b->count * IN_STRIDE * sizeof(float);
    size_t out_size = (size_t)b->count * OUT_STRIDE * sizeof(float);
    b->out = malloc(out_size);
    if (!b->out)
        return 0;
    glGenBuffers(2, buffers);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers[0]);
    glBufferData(GL_SHADER_STORAGE_BUFFER, (GLsizeiptr)in_size, b->in, GL_STATIC_DRAW);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers[1]);
    glBufferData(GL_SHADER_STORAGE_BUFFER, (GLsizeiptr)out_size, NULL, GL_STREAM_READ);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffers[0]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, buffers[1]);
    glUseProgram(program);
    glUniform1i(glGetUniformLocation(program, "u_function"), function);
    glUniform1i(glGetUniformLocation(program, "u_count"), b->count);
    glDispatchCompute((GLuint)((b->count + 63) / 64), 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers[1]);
    glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, (GLsizeiptr)out_size, b->out);
    glDeleteBuffers(2, buffers);
    dr_error err = {0};
    if (gl_check("running the optics harness", &err) != DR_OK) {
        printf("%s\n", err.message);
        return 0;
    }
    return 1;
}

/* ---- error statistics --------------------------------------------------- */

typedef struct stat {
    const char *name;
    double max_abs, max_rel;
    char at_abs[320], at_rel[320];
    long n;
    double max_excess; /* largest |got − want| − allowance */
    char at_excess[320];
} stat;

/* Records |got − want|; returns 1 when it is a new largest absolute error (the
 * caller then describes the input with stat_where). */
static inline int stat_add(stat *s, double got, double want, int *new_rel)
{
    double d = fabs(got - want);
    if (isnan(got) != isnan(want) || isinf(got) != isinf(want))
        d = INFINITY;
    else if (isnan(got) || got == want)
        d = 0.0;
    s->n++;
    *new_rel = 0;
    if (fabs(want) > 1e-30 && d / fabs(want) > s->max_rel) {
        s->max_rel = d / fabs(want);
        *new_rel = 1;
    }
    if (d > s->max_abs || (s->n == 1 && !s->at_abs[0])) {
        s->max_abs = d;
        return 1;
    }
    return 0;
}

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static inline void stat_check(stat *s, double got, double want, int dummy, const char *fmt, ...)
{
    (void)dummy;
    int new_rel;
    int new_abs = stat_add(s, got, want, &new_rel);
    if (!new_abs && !new_rel)
        return;
    char where[160];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(where, sizeof where, fmt, ap);
    va_end(ap);
    if (new_abs)
        snprintf(s->at_abs, sizeof s->at_abs, "%s (got %.9g, oracle %.17g)", where, got, want);
    if (new_rel)
        snprintf(s->at_rel, sizeof s->at_rel, "%s (got %.9g, oracle %.17g)", where, got, want);
}

/* Records |got − want| against base + allowance, where allowance is how far
 * the oracle itself moves when its inputs move by two float ulps (the
 * rounding a float evaluation cannot avoid: near TIR, grazing or a caustic
 * it is large). */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static inline void stat_check_allow(stat *s, double got, double want, double allowance,
                             const char *fmt, ...)
{
    char where[160];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(where, sizeof where, fmt, ap);
    va_end(ap);
    stat_check(s, got, want, 0, "%s", where);
    double excess = fabs(got - want) - allowance;
    if (isnan(excess))
        excess = isnan(got) == isnan(want) ? 0.0 : (double)INFINITY;
    if (excess > s->max_excess) {
        s->max_excess = excess;
        snprintf(s->at_excess, sizeof s->at_excess, "%s (got %.9g, oracle %.17g, allowance %.3g)",
                 where, got, want, allowance);
    }
}

/* Holds the error beyond the rounding allowance to limit. */
static inline void stat_report_allow(const stat *s, double limit)
{
    printf("  %s over %ld values: max abs %.3g at %s\n", s->name, s->n, s->max_abs,
           s->at_abs[0] ? s->at_abs : "-");
    printf("  %s: max beyond the 2-ulp input sensitivity %.3g at %s\n", s->name, s->max_excess,
           s->at_excess[0] ? s->at_excess : "-");
    char label[160];
    snprintf(label, sizeof label, "%s abs error beyond sensitivity", s->name);
    th_measure_le(label, s->max_excess, limit);
}

/* Prints both maxima with their inputs and holds the chosen one to limit. */
static inline void stat_report(const stat *s, double abs_limit, double rel_limit)
{
    printf("  %s over %ld values: max abs %.3g at %s\n", s->name, s->n, s->max_abs,
           s->at_abs[0] ? s->at_abs : "-");
    printf("  %s: max rel %.3g at %s\n", s->name, s->max_rel, s->at_rel[0] ? s->at_rel : "-");
    char label[160];
    if (abs_limit > 0.0) {
        snprintf(label, sizeof label, "%s abs error", s->name);
        th_measure_le(label, s->max_abs, abs_limit);
    }
    if (rel_limit > 0.0) {
        snprintf(label, sizeof label, "%s rel error", s->name);
        th_measure_le(label, s->max_rel, rel_limit);
    }
}

#define STAT(var, label) stat var = {label, 0.0, 0.0, "", "", 0, 0.0, ""}

static inline float fl(double x) { return (float)x; }
static inline double dbl(float x) { return (double)x; }
static inline dr_vec3 vec_of(const float *p) { dr_vec3 v = {p[0], p[1], p[2]}; return v; }

static inline dr_vec3 unit(double x, double y, double z)
{
    double l = sqrt(x * x + y * y + z * z);
    dr_vec3 v = {x / l, y / l, z / l};
    return v;
}

/* Rounds a vector to float and stores it; returns the stored value. */
static inline dr_vec3 put_vec(float *dst, dr_vec3 v)
{
    dst[0] = fl(v.x);
    dst[1] = fl(v.y);
    dst[2] = fl(v.z);
    return vec_of(dst);
}

static inline dr_vec3 random_unit(th_rng *rng)
{
    double z = 2.0 * th_uniform(rng) - 1.0, a = 2.0 * DR_PI * th_uniform(rng);
    double s = sqrt(1.0 - z * z);
    return unit(s * cos(a), s * sin(a), z);
}

/* Two unit vectors perpendicular to the unit v. */
static inline void perpendiculars(dr_vec3 v, dr_vec3 *a, dr_vec3 *b)
{
    dr_hemisphere_frame(v, a, b);
}

static inline void check_vec(stat *s, const float *got, dr_vec3 want, const char *what, int index)
{
    double g[3] = {got[0], got[1], got[2]}, w[3] = {want.x, want.y, want.z};
    for (int k = 0; k < 3; k++)
        stat_check(s, g[k], w[k], 0, "%s record %d component %d", what, index, k);
}

#endif

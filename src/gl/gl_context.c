/* gl_context.c — headless OpenGL through EGL: surfaceless Mesa first, then
 * EGL devices; a core-profile context with no config and no surface. */
#include "gl_context.h"

#include <epoxy/egl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { DEBUG_LOG_SIZE = 16384, MAX_EGL_DEVICES = 16 };

struct gl_context {
    EGLDisplay display;
    EGLContext context;
    int terminate_display; /* we own a reference on the display */
    int version;           /* 45, 43, 40 */
    const char *platform;
    char vendor[256], renderer[256], version_string[256], glsl_version[64];
    char note[256];
    gl_limits limits;
    int debug;
    char debug_log[DEBUG_LOG_SIZE];
    size_t debug_used;
    int debug_dropped;
};

/* The versions tried, best first; the pipeline needs 4.0, tests 4.3. */
static const int candidate_versions[][2] = {{4, 5}, {4, 3}, {4, 0}};

static const char *egl_error_name(EGLint e)
{
    switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "unknown EGL error";
    }
}

const char *gl_error_name(GLenum error)
{
    switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    default: return "unknown GL error";
    }
}

dr_status gl_check(const char *where, dr_error *err)
{
    char names[512];
    size_t used = 0;
    int count = 0;
    names[0] = '\0';
    /* Several flags can be pending; a lost context keeps returning one, so
     * the loop is bounded. */
    for (GLenum e = glGetError(); e != GL_NO_ERROR && count < 8; e = glGetError()) {
        int w = snprintf(names + used, sizeof names - used, "%s%s (0x%04x)",
                         count ? ", " : "", gl_error_name(e), (unsigned)e);
        if (w > 0 && (size_t)w < sizeof names - used)
            used += (size_t)w;
        count++;
    }
    if (count == 0)
        return DR_OK;
    return dr_error_set(err, DR_ERR_BACKEND, "GL error at %s: %s",
                        where ? where : "(unnamed place)", names);
}

static const char *debug_source_name(GLenum s)
{
    switch (s) {
    case GL_DEBUG_SOURCE_API: return "api";
    case GL_DEBUG_SOURCE_WINDOW_SYSTEM: return "window system";
    case GL_DEBUG_SOURCE_SHADER_COMPILER: return "shader compiler";
    case GL_DEBUG_SOURCE_THIRD_PARTY: return "third party";
    case GL_DEBUG_SOURCE_APPLICATION: return "application";
    default: return "other";
    }
}

static const char *debug_severity_name(GLenum s)
{
    switch (s) {
    case GL_DEBUG_SEVERITY_HIGH: return "high";
    case GL_DEBUG_SEVERITY_MEDIUM: return "medium";
    case GL_DEBUG_SEVERITY_LOW: return "low";
    default: return "notification";
    }
}

/* KHR_debug callback: appends one line to the context's own log (the
 * context travels as the user parameter; output is synchronous, so this
 * runs on the thread that made the call). */
static void GLAPIENTRY debug_message(GLenum source, GLenum type, GLuint id,
                                     GLenum severity, GLsizei length,
                                     const GLchar *message, const void *user)
{
    (void)type;
    gl_context *ctx = (gl_context *)(uintptr_t)user;
    if (!ctx)
        return;
    size_t room = sizeof ctx->debug_log - ctx->debug_used;
    int len = length >= 0 ? (int)length : (int)strlen(message);
    int w = snprintf(ctx->debug_log + ctx->debug_used, room, "[%s, %s, id %u] %.*s\n",
                     debug_source_name(source), debug_severity_name(severity),
                     (unsigned)id, len, message);
    if (w < 0 || (size_t)w >= room) {
        ctx->debug_log[ctx->debug_used] = '\0'; /* drop the partial line */
        ctx->debug_dropped++;
        return;
    }
    ctx->debug_used += (size_t)w;
}

/* Creates a context on an initialised display, trying versions from 4.5
 * down to the requested minimum. Returns EGL_NO_CONTEXT when none works. */
static EGLContext create_versioned_context(gl_context *ctx, EGLDisplay dpy,
                                           int min_version, EGLint *last_error)
{
    int no_config = epoxy_has_egl_extension(dpy, "EGL_KHR_no_config_context") ||
                    epoxy_egl_version(dpy) >= 15;
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!no_config) {
        /* Without EGL_KHR_no_config_context any config supporting desktop
         * GL will do: nothing is ever drawn to an EGL surface. */
        static const EGLint cfg_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                             EGL_SURFACE_TYPE, 0, EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(dpy, cfg_attribs, &config, 1, &n) || n < 1) {
            *last_error = eglGetError();
            return EGL_NO_CONTEXT;
        }
    }
    for (size_t i = 0; i < sizeof candidate_versions / sizeof candidate_versions[0]; i++) {
        int major = candidate_versions[i][0], minor = candidate_versions[i][1];
        if (major * 10 + minor < min_version)
            break;
        EGLint attribs[16];
        int k = 0;
        attribs[k++] = EGL_CONTEXT_MAJOR_VERSION;
        attribs[k++] = major;
        attribs[k++] = EGL_CONTEXT_MINOR_VERSION;
        attribs[k++] = minor;
        attribs[k++] = EGL_CONTEXT_OPENGL_PROFILE_MASK;
        attribs[k++] = EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT;
        if (ctx->debug) {
            attribs[k++] = EGL_CONTEXT_FLAGS_KHR;
            attribs[k++] = EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR;
        }
        attribs[k++] = EGL_NONE;
        EGLContext c = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attribs);
        if (c != EGL_NO_CONTEXT) {
            ctx->version = major * 10 + minor;
            return c;
        }
        *last_error = eglGetError();
    }
    return EGL_NO_CONTEXT;
}

/* Initialises dpy and creates a current context on it. On failure appends
 * the reason to `why` and leaves the display terminated when we own it. */
static int try_display(gl_context *ctx, EGLDisplay dpy, int owns_reference,
                       int min_version, const char *label, char *why, size_t why_size)
{
    size_t used = strlen(why);
    EGLint major = 0, minor = 0;
    if (dpy == EGL_NO_DISPLAY) {
        snprintf(why + used, why_size - used, "%s%s: no display (%s)", used ? "; " : "",
                 label, egl_error_name(eglGetError()));
        return 0;
    }
    if (!eglInitialize(dpy, &major, &minor)) {
        snprintf(why + used, why_size - used, "%s%s: eglInitialize failed (%s)",
                 used ? "; " : "", label, egl_error_name(eglGetError()));
        return 0;
    }
    const char *missing = NULL;
    if (!epoxy_has_egl_extension(dpy, "EGL_KHR_surfaceless_context"))
        missing = "EGL_KHR_surfaceless_context";
    else if (!epoxy_has_egl_extension(dpy, "EGL_KHR_create_context") &&
             epoxy_egl_version(dpy) < 15)
        missing = "EGL_KHR_create_context (or EGL 1.5)";
    if (!missing && !eglBindAPI(EGL_OPENGL_API))
        missing = "the desktop OpenGL API (eglBindAPI(EGL_OPENGL_API) failed)";
    EGLint last_error = EGL_SUCCESS;
    EGLContext c = EGL_NO_CONTEXT;
    if (!missing) {
        c = create_versioned_context(ctx, dpy, min_version, &last_error);
        if (c == EGL_NO_CONTEXT) {
            snprintf(why + used, why_size - used,
                     "%s%s (EGL %d.%d): no OpenGL core context of version >= %d.%d (%s)",
                     used ? "; " : "", label, major, minor, min_version / 10,
                     min_version % 10, egl_error_name(last_error));
        } else if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
            snprintf(why + used, why_size - used, "%s%s: eglMakeCurrent failed (%s)",
                     used ? "; " : "", label, egl_error_name(eglGetError()));
            eglDestroyContext(dpy, c);
            c = EGL_NO_CONTEXT;
        }
    } else {
        snprintf(why + used, why_size - used, "%s%s (EGL %d.%d): missing %s",
                 used ? "; " : "", label, major, minor, missing);
    }
    if (c == EGL_NO_CONTEXT) {
        if (owns_reference)
            eglTerminate(dpy);
        return 0;
    }
    ctx->display = dpy;
    ctx->context = c;
    ctx->terminate_display = owns_reference;
    ctx->platform = label;
    return 1;
}

static void copy_gl_string(char *dst, size_t size, GLenum name)
{
    const GLubyte *s = glGetString(name);
    snprintf(dst, size, "%s", s ? (const char *)s : "(unknown)");
}

dr_status gl_context_create(const gl_context_desc *desc, gl_context **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "gl_context_create: out must not be NULL");
    *out = NULL;
    int min_version = 40;
    if (desc && (desc->min_major || desc->min_minor))
        min_version = desc->min_major * 10 + desc->min_minor;
    if (min_version > 45)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "gl_context_create: OpenGL %d.%d requested, at most 4.5 is tried",
                            min_version / 10, min_version % 10);
    gl_context *ctx = calloc(1, sizeof *ctx);
    if (!ctx)
        return dr_error_set(err, DR_ERR_NOMEM, "gl_context_create: out of memory");
    ctx->debug = desc ? desc->debug != 0 : 0;

    char why[768] = "";
    int ok = 0;
    /* Client extensions live on EGL_NO_DISPLAY; libepoxy reads them there. */
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_base")) {
        snprintf(why, sizeof why, "the EGL client lacks EGL_EXT_platform_base");
    } else {
        /* A reference-counted display lets several contexts (and other
         * code) share it: eglTerminate then only drops our reference. */
        int refs = epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_KHR_display_reference");
        const EGLint ref_attribs[] = {EGL_TRACK_REFERENCES_KHR, EGL_TRUE, EGL_NONE};
        const EGLint *attribs = refs ? ref_attribs : NULL;
        if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
            EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA,
                                                      EGL_DEFAULT_DISPLAY, attribs);
            ok = try_display(ctx, dpy, refs, min_version, "surfaceless Mesa", why, sizeof why);
        } else {
            snprintf(why, sizeof why, "surfaceless Mesa: EGL_MESA_platform_surfaceless missing");
        }
        if (!ok) {
            size_t used = strlen(why);
            if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device") ||
                !epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration")) {
                snprintf(why + used, sizeof why - used,
                         "; EGL devices: EGL_EXT_platform_device / EGL_EXT_device_enumeration missing");
            } else {
                EGLDeviceEXT devices[MAX_EGL_DEVICES];
                EGLint count = 0;
                if (!eglQueryDevicesEXT(MAX_EGL_DEVICES, devices, &count) || count <= 0) {
                    snprintf(why + used, sizeof why - used, "; EGL devices: none found");
                }
                for (EGLint i = 0; i < count && !ok; i++) {
                    EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT,
                                                              devices[i], attribs);
                    ok = try_display(ctx, dpy, refs, min_version, "EGL device", why, sizeof why);
                }
            }
        }
    }
    if (!ok) {
        free(ctx);
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "EGL: no display (tried surfaceless Mesa, EGL devices): %s", why);
    }

    /* libepoxy reports the version of the current context; trust it over
     * the requested one (a driver may hand out a higher compatible one). */
    int got = epoxy_gl_version();
    if (got < min_version || !epoxy_is_desktop_gl()) {
        gl_context_destroy(ctx);
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "EGL (%s): the context is OpenGL %d.%d, need desktop OpenGL >= %d.%d",
                            ctx->platform, got / 10, got % 10, min_version / 10, min_version % 10);
    }
    if (got > ctx->version)
        ctx->version = got > 45 ? 45 : got;
    if (ctx->version < 45)
        snprintf(ctx->note, sizeof ctx->note,
                 "OpenGL 4.5 core unavailable on %s; using %d.%d (the pipeline needs 4.0, "
                 "compute-shader tests 4.3)", ctx->platform, ctx->version / 10, ctx->version % 10);

    copy_gl_string(ctx->vendor, sizeof ctx->vendor, GL_VENDOR);
    copy_gl_string(ctx->renderer, sizeof ctx->renderer, GL_RENDERER);
    copy_gl_string(ctx->version_string, sizeof ctx->version_string, GL_VERSION);
    copy_gl_string(ctx->glsl_version, sizeof ctx->glsl_version, GL_SHADING_LANGUAGE_VERSION);
    glGetIntegerv(GL_MAX_TESS_GEN_LEVEL, &ctx->limits.max_tess_gen_level);
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &ctx->limits.max_draw_buffers);
    glGetIntegerv(GL_MAX_COLOR_ATTACHMENTS, &ctx->limits.max_color_attachments);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &ctx->limits.max_texture_size);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &ctx->limits.max_renderbuffer_size);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, ctx->limits.max_viewport_dims);
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &ctx->limits.max_array_texture_layers);

    if (ctx->debug) {
        if (ctx->version >= 43 || epoxy_has_gl_extension("GL_KHR_debug")) {
            glEnable(GL_DEBUG_OUTPUT);
            /* Synchronous: the callback runs inside the offending call, on
             * this thread, so the log needs no lock. */
            glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
            glDebugMessageCallback(debug_message, ctx);
            glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, NULL, GL_TRUE);
        } else {
            snprintf(ctx->debug_log, sizeof ctx->debug_log,
                     "(debug output unavailable: GL_KHR_debug missing)\n");
            ctx->debug_used = strlen(ctx->debug_log);
        }
    }
    dr_status st = gl_check("gl_context_create (queries)", err);
    if (st != DR_OK) {
        gl_context_destroy(ctx);
        return st;
    }
    *out = ctx;
    return DR_OK;
}

void gl_context_destroy(gl_context *ctx)
{
    if (!ctx)
        return;
    if (ctx->display != EGL_NO_DISPLAY) {
        if (eglGetCurrentContext() == ctx->context) {
            if (ctx->debug && (ctx->version >= 43 || epoxy_has_gl_extension("GL_KHR_debug")))
                glDebugMessageCallback(NULL, NULL);
            eglMakeCurrent(ctx->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        if (ctx->context != EGL_NO_CONTEXT)
            eglDestroyContext(ctx->display, ctx->context);
        /* Without reference tracking an eglTerminate would pull the display
         * from under any other context on it; leave it initialised. */
        if (ctx->terminate_display)
            eglTerminate(ctx->display);
    }
    free(ctx);
}

dr_status gl_context_make_current(gl_context *ctx, dr_error *err)
{
    if (!ctx)
        return dr_error_set(err, DR_ERR_INVALID, "gl_context_make_current: ctx is NULL");
    if (!eglMakeCurrent(ctx->display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx->context))
        return dr_error_set(err, DR_ERR_BACKEND, "EGL: eglMakeCurrent failed (%s)",
                            egl_error_name(eglGetError()));
    return DR_OK;
}

const char *gl_context_vendor(const gl_context *ctx) { return ctx->vendor; }
const char *gl_context_renderer(const gl_context *ctx) { return ctx->renderer; }
const char *gl_context_version(const gl_context *ctx) { return ctx->version_string; }
const char *gl_context_glsl_version(const gl_context *ctx) { return ctx->glsl_version; }
const char *gl_context_platform(const gl_context *ctx) { return ctx->platform; }
const char *gl_context_note(const gl_context *ctx) { return ctx->note; }
int gl_context_version_number(const gl_context *ctx) { return ctx->version; }
const gl_limits *gl_context_limits(const gl_context *ctx) { return &ctx->limits; }
const char *gl_context_debug_log(const gl_context *ctx) { return ctx->debug_log; }
int gl_context_debug_dropped(const gl_context *ctx) { return ctx->debug_dropped; }

void gl_context_debug_clear(gl_context *ctx)
{
    ctx->debug_used = 0;
    ctx->debug_log[0] = '\0';
    ctx->debug_dropped = 0;
}

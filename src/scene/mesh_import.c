/* mesh_import.c — OBJ / PLY / STL meshes through assimp's C API, flattened
 * into one world-space dr_mesh (node transforms applied, then the scene's
 * scale and translate).
 *
 * The file is read into memory once (its size checked against the memory
 * budget), its header checked by mesh_precheck.c, and assimp reads it from
 * that buffer through a file IO that opens nothing else: an OBJ's "mtllib"
 * cannot make assimp read another file (a FIFO would block it for ever).
 * aiProcess_ValidateDataStructure turns assimp's inconsistent results
 * (face indices out of range, ...) into errors before its other steps run
 * on them. */
#include "scene_internal.h"

#include <assimp/cfileio.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

typedef struct xform {
    double m[3][4]; /* row-major affine part of an aiMatrix4x4 */
} xform;

static xform xform_of(const struct aiMatrix4x4 *a)
{
    xform x = {{{a->a1, a->a2, a->a3, a->a4},
                {a->b1, a->b2, a->b3, a->b4},
                {a->c1, a->c2, a->c3, a->c4}}};
    return x;
}

static xform xform_mul(const xform *p, const xform *c)
{
    xform r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 4; j++) {
            double v = p->m[i][0] * c->m[0][j] + p->m[i][1] * c->m[1][j] +
                       p->m[i][2] * c->m[2][j];
            r.m[i][j] = j == 3 ? v + p->m[i][3] : v;
        }
    }
    return r;
}

typedef struct totals {
    size_t vertices;
    size_t triangles;
    size_t other_primitives;
} totals;

static void count_node(const struct aiScene *sc, const struct aiNode *node, totals *t)
{
    for (unsigned k = 0; k < node->mNumMeshes; k++) {
        const struct aiMesh *m = sc->mMeshes[node->mMeshes[k]];
        t->vertices += m->mNumVertices;
        for (unsigned f = 0; f < m->mNumFaces; f++) {
            if (m->mFaces[f].mNumIndices == 3)
                t->triangles++;
            else
                t->other_primitives++;
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; c++)
        count_node(sc, node->mChildren[c], t);
}

typedef struct filler {
    dr_mesh *mesh;
    size_t next_vertex;
    size_t next_triangle;
    dr_vec3 scale, translate;
    int bad_index; /* a face index past its mesh's vertices */
} filler;

static void fill_node(const struct aiScene *sc, const struct aiNode *node,
                      const xform *parent, filler *f)
{
    xform local = xform_of(&node->mTransformation);
    xform world = xform_mul(parent, &local);
    for (unsigned k = 0; k < node->mNumMeshes; k++) {
        const struct aiMesh *m = sc->mMeshes[node->mMeshes[k]];
        size_t base = f->next_vertex;
        for (unsigned v = 0; v < m->mNumVertices; v++) {
            const double p[3] = {m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z};
            double w[3];
            for (int i = 0; i < 3; i++)
                w[i] = world.m[i][0] * p[0] + world.m[i][1] * p[1] + world.m[i][2] * p[2] +
                       world.m[i][3];
            w[0] = w[0] * f->scale.x + f->translate.x;
            w[1] = w[1] * f->scale.y + f->translate.y;
            w[2] = w[2] * f->scale.z + f->translate.z;
            float *out = f->mesh->positions + 3 * f->next_vertex;
            for (int i = 0; i < 3; i++)
                out[i] = (float)w[i]; /* objects.c checks the tracer's rule on them */
            f->next_vertex++;
        }
        for (unsigned t = 0; t < m->mNumFaces; t++) {
            const struct aiFace *face = &m->mFaces[t];
            uint32_t *out = f->mesh->indices + 3 * f->next_triangle;
            for (int i = 0; i < 3; i++) {
                if (face->mIndices[i] >= m->mNumVertices)
                    f->bad_index = 1;
                out[i] = (uint32_t)(base + (face->mIndices[i] < m->mNumVertices
                                                ? face->mIndices[i]
                                                : 0u));
            }
            f->next_triangle++;
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; c++)
        fill_node(sc, node->mChildren[c], &world, f);
}

/* --- the one file assimp may open, served from memory --------------------- */

typedef struct memory_file {
    const char *name; /* the only name Open accepts */
    const unsigned char *bytes;
    size_t size;
    size_t position;
    struct aiFile handle;
    int open;
} memory_file;

static memory_file *file_of(struct aiFile *f)
{
    return (memory_file *)(void *)f->UserData;
}

static size_t mem_read(struct aiFile *f, char *buffer, size_t size, size_t count)
{
    memory_file *m = file_of(f);
    if (size == 0 || count == 0)
        return 0;
    size_t left = m->size - m->position, items = left / size;
    if (items > count)
        items = count;
    memcpy(buffer, m->bytes + m->position, items * size);
    m->position += items * size;
    return items;
}

static size_t mem_write(struct aiFile *f, const char *buffer, size_t size, size_t count)
{
    (void)f;
    (void)buffer;
    (void)size;
    (void)count;
    return 0; /* read-only */
}

static size_t mem_tell(struct aiFile *f)
{
    return file_of(f)->position;
}

static size_t mem_size(struct aiFile *f)
{
    return file_of(f)->size;
}

static enum aiReturn mem_seek(struct aiFile *f, size_t offset, enum aiOrigin origin)
{
    memory_file *m = file_of(f);
    size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? m->position : m->size;
    if (offset > m->size - base)
        return aiReturn_FAILURE;
    m->position = base + offset;
    return aiReturn_SUCCESS;
}

static void mem_flush(struct aiFile *f)
{
    (void)f;
}

static struct aiFile *mem_open(struct aiFileIO *io, const char *name, const char *mode)
{
    memory_file *m = (memory_file *)(void *)io->UserData;
    if (m->open || strcmp(name, m->name) != 0 || strchr(mode, 'w') || strchr(mode, 'a'))
        return NULL;
    m->open = 1;
    m->position = 0;
    m->handle.ReadProc = mem_read;
    m->handle.WriteProc = mem_write;
    m->handle.TellProc = mem_tell;
    m->handle.FileSizeProc = mem_size;
    m->handle.SeekProc = mem_seek;
    m->handle.FlushProc = mem_flush;
    m->handle.UserData = (aiUserData)(void *)m;
    return &m->handle;
}

static void mem_close(struct aiFileIO *io, struct aiFile *f)
{
    (void)f;
    ((memory_file *)(void *)io->UserData)->open = 0;
}

/* Reads the whole file, refusing one larger than what is left of the memory
 * budget (assimp's copy is at least as large). */
static dr_status read_whole(sc_ctx *ctx, const sc_path *path, const char *file,
                            unsigned char **out, size_t *size)
{
    FILE *f = fopen(file, "rb");
    if (!f)
        return sc_fail(ctx, DR_ERR_IO, path, "cannot open \"%s\": %s", file, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return sc_fail(ctx, DR_ERR_IO, path, "\"%s\" is not a readable file", file);
    }
    size_t n = (size_t)st.st_size;
    size_t left = ctx->max_memory_bytes > ctx->memory_used
                      ? ctx->max_memory_bytes - ctx->memory_used
                      : 0;
    if (n > left) {
        fclose(f);
        return sc_fail(ctx, DR_ERR_NOMEM, path,
                       "\"%s\" is %zu bytes, more than the %zu bytes left of the memory limit "
                       "(%zu bytes, dr_scene_load_desc.max_memory_bytes)",
                       file, n, left, ctx->max_memory_bytes);
    }
    unsigned char *bytes = malloc(n ? n : 1);
    if (!bytes) {
        fclose(f);
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory for \"%s\" (%zu bytes)", file,
                       n);
    }
    size_t got = fread(bytes, 1, n, f);
    fclose(f);
    if (got != n) {
        free(bytes);
        return sc_fail(ctx, DR_ERR_IO, path, "\"%s\": short read (%zu of %zu bytes)", file, got,
                       n);
    }
    *out = bytes;
    *size = n;
    return DR_OK;
}

/* What assimp's post-processing takes for granted, checked on the scene the
 * importer made: nodes name existing meshes (and nest no deeper than
 * NODE_DEPTH_MAX, for our recursion), every face has indices in range, and
 * each mesh's primitive-type flags say what its faces are. A binary PLY
 * whose faces did not match its flags made aiProcess_Triangulate abort
 * ("numOut != pMesh->mNumFaces") even after ValidateDataStructure. */
enum { NODE_DEPTH_MAX = 256 };

static int raw_node_ok(const struct aiScene *sc, const struct aiNode *node, int depth,
                       char *why, size_t size)
{
    if (depth > NODE_DEPTH_MAX) {
        snprintf(why, size, "nodes nested deeper than %d", NODE_DEPTH_MAX);
        return 0;
    }
    for (unsigned k = 0; k < node->mNumMeshes; k++)
        if (!node->mMeshes || node->mMeshes[k] >= sc->mNumMeshes) {
            snprintf(why, size, "a node names mesh %u of %u", node->mMeshes ? node->mMeshes[k] : 0,
                     sc->mNumMeshes);
            return 0;
        }
    for (unsigned c = 0; c < node->mNumChildren; c++)
        if (!node->mChildren || !node->mChildren[c] ||
            !raw_node_ok(sc, node->mChildren[c], depth + 1, why, size))
            return 0;
    return 1;
}

static int raw_scene_ok(const struct aiScene *sc, char *why, size_t size)
{
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *m = sc->mMeshes ? sc->mMeshes[i] : NULL;
        if (!m || (m->mNumVertices && !m->mVertices) || (m->mNumFaces && !m->mFaces)) {
            snprintf(why, size, "mesh %u is incomplete", i);
            return 0;
        }
        unsigned types = 0;
        for (unsigned f = 0; f < m->mNumFaces; f++) {
            const struct aiFace *face = &m->mFaces[f];
            if (face->mNumIndices == 0 || !face->mIndices) {
                snprintf(why, size, "mesh %u, face %u has no vertex indices", i, f);
                return 0;
            }
            for (unsigned k = 0; k < face->mNumIndices; k++)
                if (face->mIndices[k] >= m->mNumVertices) {
                    snprintf(why, size, "mesh %u, face %u: index %u of %u vertices", i, f,
                             face->mIndices[k], m->mNumVertices);
                    return 0;
                }
            types |= face->mNumIndices == 1   ? aiPrimitiveType_POINT
                     : face->mNumIndices == 2 ? aiPrimitiveType_LINE
                     : face->mNumIndices == 3 ? aiPrimitiveType_TRIANGLE
                                              : aiPrimitiveType_POLYGON;
        }
        const unsigned known = aiPrimitiveType_POINT | aiPrimitiveType_LINE |
                               aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON;
        if ((m->mPrimitiveTypes & known) != types) {
            snprintf(why, size,
                     "mesh %u: its faces (primitive types 0x%x) are not what the importer "
                     "declared (0x%x)",
                     i, types, m->mPrimitiveTypes & known);
            return 0;
        }
    }
    return raw_node_ok(sc, sc->mRootNode, 0, why, size);
}

static int supported_extension(const char *file)
{
    const char *dot = strrchr(file, '.');
    return dot && (strcasecmp(dot, ".obj") == 0 || strcasecmp(dot, ".ply") == 0 ||
                   strcasecmp(dot, ".stl") == 0);
}

dr_status sc_mesh_import(sc_ctx *ctx, const sc_path *path, const char *file, dr_vec3 scale,
                         dr_vec3 translate, dr_mesh *out)
{
    memset(out, 0, sizeof *out);
    if (!supported_extension(file))
        return sc_fail(ctx, DR_ERR_UNSUPPORTED, path,
                       "\"%s\": only .obj, .ply and .stl meshes are supported", file);
    unsigned char *bytes = NULL;
    size_t size = 0;
    dr_status s = read_whole(ctx, path, file, &bytes, &size);
    if (!s)
        s = sc_mesh_precheck(ctx, path, file, bytes, size);
    if (s) {
        free(bytes);
        return s;
    }
    memory_file mf = {file, bytes, size, 0, {0}, 0};
    struct aiFileIO io = {mem_open, mem_close, (aiUserData)(void *)&mf};
    /* Two steps: the importer and ValidateDataStructure, then our own check
     * of what they left, and only then the post-processing, whose asserts
     * abort the process on data they do not expect. */
    const struct aiScene *sc = aiImportFileEx(file, aiProcess_ValidateDataStructure, &io);
    free(bytes);
    if (!sc || !sc->mRootNode) {
        s = sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": cannot import: %s", file,
                    aiGetErrorString());
        aiReleaseImport(sc);
        return s;
    }
    char why[256];
    if (!raw_scene_ok(sc, why, sizeof why)) {
        aiReleaseImport(sc);
        return sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": cannot import: %s", file, why);
    }
    sc = aiApplyPostProcessing(sc, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!sc || !sc->mRootNode) {
        s = sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": cannot post-process: %s", file,
                    aiGetErrorString());
        aiReleaseImport(sc);
        return s;
    }
    totals t = {0, 0, 0};
    count_node(sc, sc->mRootNode, &t);
    if (t.other_primitives)
        s = sc_fail(ctx, DR_ERR_INVALID, path,
                    "\"%s\": %zu point or line primitives (only triangles are drawn)", file,
                    t.other_primitives);
    else if (t.triangles == 0)
        s = sc_fail(ctx, DR_ERR_INVALID, path, "\"%s\": holds no triangles", file);
    else if (t.vertices > UINT32_MAX)
        s = sc_fail(ctx, DR_ERR_INVALID, path, "\"%s\": %zu vertices exceed 32-bit indices",
                    file, t.vertices);
    if (!s)
        s = sc_reserve(ctx, path, t.vertices, 3 * sizeof(float), "mesh vertices");
    if (!s)
        s = sc_reserve(ctx, path, t.triangles, 3 * sizeof(uint32_t), "mesh triangles");
    if (!s) {
        out->positions = malloc(t.vertices * 3 * sizeof(float));
        out->indices = malloc(t.triangles * 3 * sizeof(uint32_t));
        if (!out->positions || !out->indices)
            s = sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory for \"%s\"", file);
    }
    if (!s) {
        out->vertex_count = t.vertices;
        out->triangle_count = t.triangles;
        xform identity = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
        filler f = {out, 0, 0, scale, translate, 0};
        fill_node(sc, sc->mRootNode, &identity, &f);
        if (f.bad_index) /* defensive: ValidateDataStructure refuses these */
            s = sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": a face index is out of range", file);
    }
    aiReleaseImport(sc);
    if (s)
        sc_mesh_free(out);
    return s;
}

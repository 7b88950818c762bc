/* mesh_import.c — OBJ / PLY / STL meshes through assimp's C API, flattened
 * into one world-space dr_mesh (node transforms applied, then the scene's
 * scale and translate). */
#include "scene_internal.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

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
    int non_finite;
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
            for (int i = 0; i < 3; i++) {
                out[i] = (float)w[i];
                if (!isfinite(out[i]))
                    f->non_finite = 1;
            }
            f->next_vertex++;
        }
        for (unsigned t = 0; t < m->mNumFaces; t++) {
            const struct aiFace *face = &m->mFaces[t];
            uint32_t *out = f->mesh->indices + 3 * f->next_triangle;
            for (int i = 0; i < 3; i++)
                out[i] = (uint32_t)(base + face->mIndices[i]);
            f->next_triangle++;
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; c++)
        fill_node(sc, node->mChildren[c], &world, f);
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
    const struct aiScene *sc =
        aiImportFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!sc || !sc->mRootNode)
        return sc_fail(ctx, DR_ERR_PARSE, path, "\"%s\": cannot import: %s", file,
                       aiGetErrorString());
    totals t = {0, 0, 0};
    count_node(sc, sc->mRootNode, &t);
    dr_status s = DR_OK;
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
        if (f.non_finite)
            s = sc_fail(ctx, DR_ERR_INVALID, path, "\"%s\": a vertex is not finite", file);
    }
    aiReleaseImport(sc);
    if (s)
        sc_mesh_free(out);
    return s;
}

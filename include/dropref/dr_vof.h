/* dr_vof.h — droplets from a CFD volume-of-fluid field (docs/vof.md).
 *
 * A dr_vof_field is a scalar cell field (the liquid volume fraction α) on
 * its grid: every cell's centre and volume, and which cells share a face.
 * It is read from
 *   - an OpenFOAM case directory (constant/polyMesh or TIME/polyMesh:
 *     points, faces, owner, neighbour; the field file of a time directory;
 *     ASCII or binary, plain or .gz; uniform or nonuniform internalField),
 *   - a VTK legacy file (.vtk: STRUCTURED_POINTS, RECTILINEAR_GRID,
 *     UNSTRUCTURED_GRID; ASCII or BINARY),
 *   - a VTK XML file (.vti, .vtr, .vtu, or a .vtm naming one; ascii, base64
 *     and appended raw or base64 data, zlib-compressed or not),
 * or built from an array (a regular grid). dr_vof_extract turns it into
 * droplets by one of two rules:
 *   - DR_VOF_RULE_COMPONENTS: the connected components of the cells above
 *     the threshold (face neighbours, union-find); each component of at most
 *     max_cells cells is one sphere of volume Σ α·V at its α·V-weighted
 *     centroid; larger ones are bulk liquid, counted and left out;
 *   - DR_VOF_RULE_PAPER: a cell above the threshold whose face neighbours
 *     are all below it is one sphere of volume α·V at the cell centre.
 *
 * Every declared size is checked against the bytes that hold it and against
 * max_memory_bytes before anything is allocated; errors name the file and
 * the line (text) or byte offset (binary). Readers work on memory buffers,
 * so a file and the same bytes in memory give the same result.
 */
#ifndef DROPREF_DR_VOF_H
#define DROPREF_DR_VOF_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dr_vof_field dr_vof_field;

typedef enum dr_vof_format {
    DR_VOF_FORMAT_AUTO = 0,   /* a directory is an OpenFOAM case; a file is told by its bytes */
    DR_VOF_FORMAT_OPENFOAM,
    DR_VOF_FORMAT_VTK_LEGACY,
    DR_VOF_FORMAT_VTK_XML
} dr_vof_format;

#define DR_VOF_DEFAULT_FIELD "alpha.water"
#define DR_VOF_DEFAULT_MAX_CELLS ((size_t)2000000000)   /* cell indices are 32-bit */
#define DR_VOF_DEFAULT_MAX_MEMORY ((size_t)4 << 30)

/* Zero fields mean the defaults. */
typedef struct dr_vof_read_desc {
    dr_vof_format format;
    /* The cell field. NULL: "alpha.water"; for VTK, when no cell array has
     * that name, the only cell array whose name starts with "alpha". */
    const char *field;
    /* OpenFOAM: the time directory, matched by its numeric value ("0.5"
     * finds 0.50). NULL: the latest time that holds the field. */
    const char *time;
    size_t max_cells;        /* default DR_VOF_DEFAULT_MAX_CELLS */
    size_t max_memory_bytes; /* everything the reader holds at once; default 4 GiB */
} dr_vof_read_desc;

/* Reads a case directory or a file (see the top of this header). */
dr_status dr_vof_read(const char *path, const dr_vof_read_desc *desc, dr_vof_field **out,
                      dr_error *err);

/* One VTK file (legacy or XML, told by its first bytes) from memory. name
 * prefixes messages (NULL: "<memory>"). A .vtm (which names another file)
 * is not accepted here. */
dr_status dr_vof_read_vtk_memory(const void *bytes, size_t size, const char *name,
                                 const dr_vof_read_desc *desc, dr_vof_field **out,
                                 dr_error *err);

/* The five files of an OpenFOAM case from memory (each plain or gzip). */
typedef struct dr_vof_openfoam_files {
    const char *name; /* prefixes messages, e.g. the case directory (NULL: "<memory>") */
    const void *points, *faces, *owner, *neighbour, *field;
    size_t points_size, faces_size, owner_size, neighbour_size, field_size;
} dr_vof_openfoam_files;

dr_status dr_vof_read_openfoam_memory(const dr_vof_openfoam_files *files,
                                      const dr_vof_read_desc *desc, dr_vof_field **out,
                                      dr_error *err);

/* A regular grid of nx·ny·nz cells (x fastest), cell (i, j, k) spanning
 * origin + (i, j, k)·spacing to origin + (i+1, j+1, k+1)·spacing; alpha has
 * nx·ny·nz values and is copied. */
typedef struct dr_vof_grid_desc {
    size_t nx, ny, nz;
    dr_vec3 origin;
    dr_vec3 spacing; /* each > 0 */
    const double *alpha;
    const char *field_name; /* NULL: "alpha" */
    size_t max_memory_bytes; /* default 4 GiB */
} dr_vof_grid_desc;

dr_status dr_vof_field_create_grid(const dr_vof_grid_desc *desc, dr_vof_field **out,
                                   dr_error *err);

void dr_vof_field_destroy(dr_vof_field *field);

typedef struct dr_vof_field_info {
    const char *source;     /* what was read: the file or case directory */
    const char *field_name;
    const char *time;       /* OpenFOAM: the time directory read; else "" */
    const char *grid_kind;  /* "regular", "rectilinear", "polyhedral" */
    size_t cell_count;
    size_t face_pair_count; /* interior faces (pairs of cells sharing one) */
    double alpha_min, alpha_max;
    double total_volume;    /* Σ V */
    double liquid_volume;   /* Σ α·V over every cell */
    dr_vec3 bounds_min, bounds_max; /* of the cell centres */
    size_t memory_bytes;    /* what the field holds */
} dr_vof_field_info;

void dr_vof_field_get_info(const dr_vof_field *field, dr_vof_field_info *out);

/* Cell i's centre, volume and α (i < cell_count; else DR_ERR_INVALID). */
dr_status dr_vof_field_cell(const dr_vof_field *field, size_t i, dr_vec3 *centre,
                            double *volume, double *alpha, dr_error *err);

typedef enum dr_vof_rule {
    DR_VOF_RULE_COMPONENTS = 0,
    DR_VOF_RULE_PAPER = 1
} dr_vof_rule;

#define DR_VOF_DEFAULT_THRESHOLD 0.5
#define DR_VOF_DEFAULT_MAX_COMPONENT_CELLS ((size_t)1000)
enum { DR_VOF_HISTOGRAM_BINS = 32 };

/* Zero fields mean the defaults. */
typedef struct dr_vof_extract_desc {
    dr_vof_rule rule;
    double threshold;        /* a cell is liquid when α > threshold; default 0.5, finite, > 0 */
    size_t max_cells;        /* components: larger ones are bulk; default 1000 */
    size_t max_droplets;     /* default 10^8 */
    size_t max_memory_bytes; /* default 4 GiB */
} dr_vof_extract_desc;

typedef struct dr_vof_extract_stats {
    dr_vof_rule rule;
    double threshold;
    size_t max_cells;
    size_t cells;            /* in the field */
    size_t cells_above;      /* α > threshold */
    size_t components;       /* components of cells above (each rule counts them) */
    size_t droplets;         /* spheres written */
    size_t bulk_components;  /* components: more than max_cells cells, left out */
    size_t bulk_cells;
    double bulk_volume;      /* Σ α·V of the bulk components */
    size_t paper_skipped;    /* paper: cells above with a neighbour above */
    double droplet_volume;   /* Σ of the spheres' volumes */
    double liquid_volume;    /* Σ α·V over every cell of the field */
    /* Components by cell count: bin k counts those with [2^k, 2^(k+1)) cells
     * (bulk included). */
    size_t cells_histogram[DR_VOF_HISTOGRAM_BINS];
    size_t largest_component_cells;
} dr_vof_extract_stats;

/* The droplets, in the order of their first cell. *droplets is malloc'ed
 * (free with free()); *count may be 0 (then *droplets is NULL). stats may be
 * NULL. */
dr_status dr_vof_extract(const dr_vof_field *field, const dr_vof_extract_desc *desc,
                         dr_droplet **droplets, size_t *count, dr_vof_extract_stats *stats,
                         dr_error *err);

/* "components" / "paper"; NULL for a value outside the enum. */
const char *dr_vof_rule_name(dr_vof_rule rule);

#ifdef __cplusplus
}
#endif
#endif

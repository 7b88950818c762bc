/* exr_write.c — dr_exr_write(): a single-part scanline EXR through the
 * OpenEXR Core C API, written to a temporary file and renamed on success. */
#include "dropref/dr_atomic_file.h"
#include "dropref/dr_image.h"
#include "exr_common.h"
#include "exr_zip.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* EXR names are at most 31 bytes unless the "long names" flag is set, which
 * allows 255; we set it only when a name needs it, so ordinary files stay
 * readable by the oldest readers. */
enum { SHORT_NAME_MAX = 31, LONG_NAME_MAX = 255 };

static const char *const required_attributes[] = {
    "channels",         "compression",        "dataWindow",
    "displayWindow",    "lineOrder",          "pixelAspectRatio",
    "screenWindowCenter", "screenWindowWidth",
};

static int compare_channel_names(const void *a, const void *b)
{
    const dr_exr_channel *const *ca = a;
    const dr_exr_channel *const *cb = b;
    return strcmp((*ca)->name, (*cb)->name);
}

static dr_status check_name(const char *path, const char *kind, size_t index,
                            const char *name, int *needs_long_names,
                            dr_error *err)
{
    if (!name || !name[0])
        return dr_error_set(err, DR_ERR_INVALID, "%s: %s %zu has an empty name",
                            path, kind, index);
    size_t n = strlen(name);
    if (n > LONG_NAME_MAX)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: %s %zu name \"%.40s...\" is %zu bytes "
                            "(EXR allows at most %d)",
                            path, kind, index, name, n, LONG_NAME_MAX);
    if (n > SHORT_NAME_MAX)
        *needs_long_names = 1;
    return DR_OK;
}

/* All header attribute names: not empty, not reserved, not repeated. */
static dr_status check_attributes(const char *path, const dr_exr_desc *d,
                                  int *needs_long_names, dr_error *err)
{
    size_t total = d->string_count + d->double_count + d->int_count;
    for (size_t i = 0; i < total; i++) {
        const char *name = i < d->string_count
                               ? d->strings[i].name
                               : i < d->string_count + d->double_count
                                     ? d->doubles[i - d->string_count].name
                                     : d->ints[i - d->string_count -
                                               d->double_count].name;
        if (i < d->string_count && !d->strings[i].value)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: string attribute \"%s\" has a NULL value",
                                path, name ? name : "");
        dr_status s = check_name(path, "attribute", i, name, needs_long_names,
                                 err);
        if (s != DR_OK)
            return s;
        for (size_t r = 0; r < sizeof required_attributes /
                                   sizeof required_attributes[0]; r++)
            if (strcmp(name, required_attributes[r]) == 0)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "%s: attribute \"%s\" is a required EXR "
                                    "header attribute the writer sets itself",
                                    path, name);
        /* Attribute counts are small (metadata): quadratic is fine. */
        for (size_t j = 0; j < i; j++) {
            const char *other =
                j < d->string_count
                    ? d->strings[j].name
                    : j < d->string_count + d->double_count
                          ? d->doubles[j - d->string_count].name
                          : d->ints[j - d->string_count - d->double_count].name;
            if (strcmp(name, other) == 0)
                return dr_error_set(err, DR_ERR_INVALID,
                                    "%s: attribute \"%s\" is given twice",
                                    path, name);
        }
    }
    return DR_OK;
}

static dr_status check_desc(const char *path, const dr_exr_desc *d,
                            int *needs_long_names, dr_error *err)
{
    if (d->width <= 0 || d->height <= 0)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: image size %dx%d (both must be > 0)", path,
                            d->width, d->height);
    /* The encoder takes the line stride in bytes as int32; the pixel count
     * must fit size_t for the caller's arrays to exist at all. */
    if ((uint64_t)d->width * sizeof(float) > INT32_MAX ||
        (uint64_t)d->width * (uint64_t)d->height > SIZE_MAX / sizeof(float))
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: image size %dx%d is too large", path, d->width,
                            d->height);
    if (d->half != 0 && d->half != 1)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: half = %d (0 = float, 1 = half)", path,
                            d->half);
    if (d->compression != DR_EXR_COMPRESSION_ZIP &&
        d->compression != DR_EXR_COMPRESSION_NONE)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: unknown compression %d", path,
                            (int)d->compression);
    if (d->threads < 0)
        return dr_error_set(err, DR_ERR_INVALID, "%s: threads = %d (0 = every core)", path,
                            d->threads);
    if (d->zip_level < 0 || d->zip_level > 9)
        return dr_error_set(err, DR_ERR_INVALID, "%s: zip_level = %d (1 .. 9, 0 = default)",
                            path, d->zip_level);
    if (d->channel_count == 0 || !d->channels)
        return dr_error_set(err, DR_ERR_INVALID, "%s: no channels to write",
                            path);
    if (d->channel_count > INT16_MAX)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: %zu channels (at most %d)", path,
                            d->channel_count, INT16_MAX);
    if ((d->string_count && !d->strings) || (d->double_count && !d->doubles) ||
        (d->int_count && !d->ints))
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: an attribute count is set but its array is "
                            "NULL", path);
    for (size_t i = 0; i < d->channel_count; i++) {
        dr_status s = check_name(path, "channel", i, d->channels[i].name,
                                 needs_long_names, err);
        if (s != DR_OK)
            return s;
        if (!d->channels[i].data)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: channel \"%s\" has no data", path,
                                d->channels[i].name);
    }
    return check_attributes(path, d, needs_long_names, err);
}

/* Header: required attributes, sorted channels, metadata. */
static exr_result_t define_header(exr_context_t ctxt, const dr_exr_desc *d,
                                  const dr_exr_channel *const *sorted,
                                  int needs_long_names)
{
    int part = 0;
    exr_result_t rv = EXR_ERR_SUCCESS;
    if (needs_long_names)
        rv = exr_set_longname_support(ctxt, 1);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_add_part(ctxt, NULL, EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(
            ctxt, part, d->width, d->height,
            d->compression == DR_EXR_COMPRESSION_NONE ? EXR_COMPRESSION_NONE
                                                      : EXR_COMPRESSION_ZIP);
    if (rv == EXR_ERR_SUCCESS && d->compression == DR_EXR_COMPRESSION_ZIP)
        rv = exr_set_zip_compression_level(ctxt, part,
                                           d->zip_level ? d->zip_level : DR_EXR_DEFAULT_ZIP_LEVEL);
    for (size_t i = 0; rv == EXR_ERR_SUCCESS && i < d->channel_count; i++)
        rv = exr_add_channel(ctxt, part, sorted[i]->name,
                             d->half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT,
                             EXR_PERCEPTUALLY_LINEAR, 1, 1);
    for (size_t i = 0; rv == EXR_ERR_SUCCESS && i < d->string_count; i++)
        rv = exr_attr_set_string(ctxt, part, d->strings[i].name,
                                 d->strings[i].value);
    for (size_t i = 0; rv == EXR_ERR_SUCCESS && i < d->double_count; i++)
        rv = exr_attr_set_double(ctxt, part, d->doubles[i].name,
                                 d->doubles[i].value);
    for (size_t i = 0; rv == EXR_ERR_SUCCESS && i < d->int_count; i++)
        rv = exr_attr_set_int(ctxt, part, d->ints[i].name,
                              (int32_t)d->ints[i].value);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(ctxt);
    return rv;
}

static const dr_exr_channel *find_channel(const dr_exr_channel *const *sorted,
                                          size_t count, const char *name)
{
    dr_exr_channel key = {name, NULL};
    const dr_exr_channel *key_ptr = &key;
    const dr_exr_channel *const *hit =
        bsearch(&key_ptr, sorted, count, sizeof *sorted, compare_channel_names);
    return hit ? *hit : NULL;
}

/* Pixel data. Chunks (16 scanlines with zip) are packed and compressed on
 * worker threads, each through its own encode pipeline (ZIP through
 * exr_zip.c), and handed to the calling thread, which writes
 * them in increasing y: the file is the same for any number of threads. A worker may run at most `window` chunks ahead
 * of the writer, so the compressed chunks held at once stay few. The
 * encoder converts our float input to the stored type (half: round to
 * nearest even). */

typedef struct chunk_slot {
    uint8_t *bytes; /* the chunk as stored (compressed, or packed) */
    size_t size;
    int ready;
    exr_result_t rv;
} chunk_slot;

typedef struct chunk_job {
    exr_context_t ctxt;
    const dr_exr_desc *desc;
    const dr_exr_channel *const *sorted;
    int lines, chunk_count, window;
    pthread_mutex_t lock;
    pthread_cond_t changed;
    int next_chunk; /* the next chunk a worker takes */
    int written;    /* chunks the writer has written */
    int failed;
    chunk_slot *slots;
} chunk_job;

/* What a worker's pipeline carries: the slot of the chunk it encodes and
 * the file's zip level. */
typedef struct worker_state {
    chunk_slot *slot;
    int zip_level;
} worker_state;

static exr_result_t compress_zip(exr_encode_pipeline_t *encoder)
{
    return exr_zip_compress(encoder, ((worker_state *)encoder->encoding_user_data)->zip_level);
}

/* The encode pipeline's last step, replaced: keep the stored bytes for the
 * writer instead of writing them from this thread. */
static exr_result_t capture_chunk(exr_encode_pipeline_t *encoder)
{
    chunk_slot *slot = ((worker_state *)encoder->encoding_user_data)->slot;
    slot->size = encoder->compressed_bytes;
    slot->bytes = malloc(slot->size ? slot->size : 1);
    if (!slot->bytes)
        return EXR_ERR_OUT_OF_MEMORY;
    memcpy(slot->bytes, encoder->compressed_buffer, slot->size);
    return EXR_ERR_SUCCESS;
}

/* The pipeline's wait for its turn to write, replaced: this thread does
 * not write (the writer takes the chunks in order). */
static exr_result_t no_turn_to_wait(exr_encode_pipeline_t *encoder)
{
    (void)encoder;
    return EXR_ERR_SUCCESS;
}

static exr_result_t encode_chunk(chunk_job *job, int index, exr_encode_pipeline_t *encoder,
                                 worker_state *state, int *initialized)
{
    const dr_exr_desc *d = job->desc;
    exr_chunk_info_t chunk;
    exr_result_t rv = exr_write_scanline_chunk_info(job->ctxt, 0, index * job->lines, &chunk);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    int first = !*initialized;
    rv = first ? exr_encoding_initialize(job->ctxt, 0, &chunk, encoder)
               : exr_encoding_update(job->ctxt, 0, &chunk, encoder);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    *initialized = 1;
    if (first) { /* every buffer of the pipeline through one allocator */
        encoder->alloc_fn = exr_zip_alloc;
        encoder->free_fn = exr_zip_free;
    }
    for (int16_t c = 0; c < encoder->channel_count; c++) {
        exr_coding_channel_info_t *info = &encoder->channels[c];
        const dr_exr_channel *src = find_channel(job->sorted, d->channel_count, info->channel_name);
        if (!src)
            return EXR_ERR_INVALID_ARGUMENT; /* cannot happen: we named them */
        info->encode_from_ptr =
            (const uint8_t *)(src->data + (size_t)chunk.start_y * (size_t)d->width);
        info->user_pixel_stride = (int32_t)sizeof(float);
        info->user_line_stride = (int32_t)sizeof(float) * d->width;
        info->user_bytes_per_element = (int16_t)sizeof(float);
        info->user_data_type = EXR_PIXEL_FLOAT;
    }
    rv = exr_encoding_choose_default_routines(job->ctxt, 0, encoder);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    if (d->compression == DR_EXR_COMPRESSION_ZIP)
        encoder->compress_fn = compress_zip;
    encoder->yield_until_ready_fn = no_turn_to_wait;
    encoder->write_fn = capture_chunk;
    state->slot = &job->slots[index];
    encoder->encoding_user_data = state;
    return exr_encoding_run(job->ctxt, 0, encoder);
}

static void *chunk_worker(void *arg)
{
    chunk_job *job = arg;
    exr_encode_pipeline_t encoder;
    memset(&encoder, 0, sizeof encoder);
    int initialized = 0;
    const dr_exr_desc *d = job->desc;
    worker_state state = {NULL, d->zip_level ? d->zip_level : DR_EXR_DEFAULT_ZIP_LEVEL};
    for (;;) {
        pthread_mutex_lock(&job->lock);
        while (!job->failed && job->next_chunk < job->chunk_count &&
               job->next_chunk >= job->written + job->window)
            pthread_cond_wait(&job->changed, &job->lock);
        int index = job->failed ? job->chunk_count : job->next_chunk++;
        pthread_mutex_unlock(&job->lock);
        if (index >= job->chunk_count)
            break;
        exr_result_t rv = encode_chunk(job, index, &encoder, &state, &initialized);
        pthread_mutex_lock(&job->lock);
        job->slots[index].rv = rv;
        job->slots[index].ready = 1;
        pthread_cond_broadcast(&job->changed);
        pthread_mutex_unlock(&job->lock);
    }
    if (initialized)
        exr_encoding_destroy(job->ctxt, &encoder);
    return NULL;
}

enum { MAX_WRITE_THREADS = 64 };

static int write_threads(const dr_exr_desc *d)
{
    long n = d->threads > 0 ? d->threads : sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > MAX_WRITE_THREADS ? MAX_WRITE_THREADS : (int)n);
}

static exr_result_t write_pixels(exr_context_t ctxt, const dr_exr_desc *d,
                                 const dr_exr_channel *const *sorted)
{
    int32_t lines = 0;
    exr_result_t rv = exr_get_scanlines_per_chunk(ctxt, 0, &lines);
    if (rv != EXR_ERR_SUCCESS)
        return rv;
    if (lines <= 0)
        return EXR_ERR_INVALID_ARGUMENT;
    chunk_job job;
    memset(&job, 0, sizeof job);
    job.ctxt = ctxt;
    job.desc = d;
    job.sorted = sorted;
    job.lines = lines;
    job.chunk_count = (d->height + lines - 1) / lines;
    int threads = write_threads(d);
    if (threads > job.chunk_count)
        threads = job.chunk_count;
    job.window = 4 * threads;
    job.slots = calloc((size_t)job.chunk_count, sizeof *job.slots);
    if (!job.slots)
        return EXR_ERR_OUT_OF_MEMORY;
    pthread_mutex_init(&job.lock, NULL);
    pthread_cond_init(&job.changed, NULL);
    pthread_t tid[MAX_WRITE_THREADS];
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, chunk_worker, &job) != 0)
            break;
    if (started == 0)
        rv = EXR_ERR_OUT_OF_MEMORY;
    for (int c = 0; started > 0 && c < job.chunk_count; c++) {
        pthread_mutex_lock(&job.lock);
        while (!job.slots[c].ready)
            pthread_cond_wait(&job.changed, &job.lock);
        pthread_mutex_unlock(&job.lock);
        chunk_slot *slot = &job.slots[c];
        rv = slot->rv;
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_write_scanline_chunk(ctxt, 0, c * lines, slot->bytes, slot->size);
        free(slot->bytes);
        slot->bytes = NULL;
        pthread_mutex_lock(&job.lock);
        job.written = c + 1;
        if (rv != EXR_ERR_SUCCESS)
            job.failed = 1;
        pthread_cond_broadcast(&job.changed);
        pthread_mutex_unlock(&job.lock);
        if (rv != EXR_ERR_SUCCESS)
            break;
    }
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    for (int c = 0; c < job.chunk_count; c++)
        free(job.slots[c].bytes);
    free(job.slots);
    pthread_cond_destroy(&job.changed);
    pthread_mutex_destroy(&job.lock);
    return rv;
}

dr_status dr_exr_write(const char *path, const dr_exr_desc *desc,
                       dr_error *err)
{
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID, "dr_exr_write: empty path");
    if (!desc)
        return dr_error_set(err, DR_ERR_INVALID, "%s: no image description",
                            path);
    int needs_long_names = 0;
    dr_status status = check_desc(path, desc, &needs_long_names, err);
    if (status != DR_OK)
        return status;

    const dr_exr_channel **sorted = malloc(desc->channel_count * sizeof *sorted);
    if (!sorted)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    for (size_t i = 0; i < desc->channel_count; i++)
        sorted[i] = &desc->channels[i];
    qsort(sorted, desc->channel_count, sizeof *sorted, compare_channel_names);
    for (size_t i = 1; i < desc->channel_count; i++)
        if (strcmp(sorted[i - 1]->name, sorted[i]->name) == 0) {
            dr_error_set(err, DR_ERR_INVALID,
                         "%s: channel \"%s\" is given twice", path,
                         sorted[i]->name);
            free(sorted);
            return DR_ERR_INVALID;
        }

    dr_atomic_file file;
    status = dr_atomic_begin(path, &file, err);
    if (status != DR_OK) {
        free(sorted);
        return status;
    }
    dr_exr_stream stream = {file.fd, ""};
    exr_context_initializer_t init = dr_exr_stream_initializer(&stream, 1);
    exr_context_t ctxt = NULL;
    exr_result_t rv = exr_start_write(&ctxt, file.temp_path,
                                      EXR_WRITE_FILE_DIRECTLY, &init);
    const char *step = "starting the OpenEXR writer";
    if (rv == EXR_ERR_SUCCESS) {
        step = "writing the EXR header";
        rv = define_header(ctxt, desc, sorted, needs_long_names);
    }
    if (rv == EXR_ERR_SUCCESS) {
        step = "writing EXR pixels";
        rv = write_pixels(ctxt, desc, sorted);
    }
    if (ctxt) {
        /* exr_finish writes the chunk offset table: part of a good write. */
        exr_result_t finish = exr_finish(&ctxt);
        if (rv == EXR_ERR_SUCCESS && finish != EXR_ERR_SUCCESS) {
            step = "finishing the EXR file";
            rv = finish;
        }
    }
    free(sorted);
    if (rv != EXR_ERR_SUCCESS) {
        dr_atomic_abort(&file);
        return dr_exr_fail(err, DR_ERR_BACKEND, &stream, rv, path, step);
    }
    return dr_atomic_commit(&file, err);
}

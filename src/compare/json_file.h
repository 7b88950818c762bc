/* json_file.h — a jansson value written to a file atomically (not installed). */
#ifndef DROPREF_COMPARE_JSON_FILE_H
#define DROPREF_COMPARE_JSON_FILE_H

#include <jansson.h>

#include "dropref/dr_error.h"

/* Writes `root` indented by 2 with 17 significant digits and a final
 * newline to a temporary file renamed over path (dr_atomic_file.h). */
dr_status compare_json_write_file(const json_t *root, const char *path, dr_error *err);

#endif

/* exr_header_sizes.h — an OpenEXR file's header checked against its size
 * before OpenImageIO reads it (never installed).
 *
 * OpenImageIO reads EXR with OpenEXR's C++ library, whose header reader
 * allocates each attribute's declared size before reading it: a 423-byte
 * file declaring a 721 MB string attribute made it allocate 721 MB (and up
 * to 2 GiB for another size). The files dropref's own reader hands on
 * (tiled, multi-part, subsampled: oiio_loader.c) are walked here first,
 * attribute by attribute (name, type, 32-bit size), every header of a
 * multi-part file included; a size beyond the bytes the file has left is an
 * error with the attribute's name and byte offset. */
#ifndef DROPREF_IO_EXR_HEADER_SIZES_H
#define DROPREF_IO_EXR_HEADER_SIZES_H

#include "dropref/dr_error.h"

/* DR_OK when every attribute of every header fits in the file; otherwise
 * DR_ERR_PARSE ("PATH: byte offset 78: attribute "\x80" declares 721420301
 * bytes, but only 332 are left in the file") or DR_ERR_IO. The file must
 * start with the OpenEXR magic number (the caller checked it). */
dr_status dr_exr_check_header_sizes(const char *path, dr_error *err);

#endif

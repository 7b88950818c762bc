// oiio_bridge.cpp — the only C++ in dropref: reading any image format
// through OpenImageIO, behind the C interface of dr_image.h.
// Built as a module that oiio_loader.c opens on first use (oiio_module.h).
// No exception escapes: every entry point catches them and returns a status.
#include "dropref/dr_image.h"
#include "oiio_module.h"

#include <OpenImageIO/imageio.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>

namespace {

// The sRGB decoding (IEC 61966-2-1), on doubles.
double srgb_decode(double v)
{
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

// Inverse of the ITU-R BT.709 camera transfer function (OpenImageIO labels
// PNM and some video formats "Rec709").
double rec709_decode(double v)
{
    return v < 0.081 ? v / 4.5 : std::pow((v + 0.099) / 1.099, 1.0 / 0.45);
}

std::string lower(std::string s)
{
    for (char &c : s)
        c = (char)std::tolower((unsigned char)c);
    return s;
}

// OpenImageIO keeps a per-thread error string besides the per-object one.
std::string oiio_message(const std::string &object_error)
{
    std::string global = OIIO::geterror();
    if (!object_error.empty())
        return object_error;
    return global.empty() ? std::string("unknown OpenImageIO error") : global;
}

enum class transfer { linear, srgb, rec709, gamma, unsupported };

// The rule documented at dr_image_read_linear() in dr_image.h.
transfer choose_transfer(const OIIO::ImageSpec &spec, double *gamma)
{
    std::string name = lower(spec.get_string_attribute("oiio:ColorSpace"));
    *gamma = (double)spec.get_float_attribute("oiio:Gamma", 0.0f);
    if (name.empty()) {
        bool integer = spec.format.basetype != OIIO::TypeDesc::HALF &&
                       spec.format.basetype != OIIO::TypeDesc::FLOAT &&
                       spec.format.basetype != OIIO::TypeDesc::DOUBLE;
        return integer ? transfer::srgb : transfer::linear;
    }
    if (name == "srgb")
        return transfer::srgb;
    if (name == "rec709")
        return transfer::rec709;
    if (name == "linear" || name == "scene_linear" ||
        name.compare(0, 4, "lin_") == 0)
        return transfer::linear;
    if (name.compare(0, 14, "gammacorrected") == 0) {
        if (!(*gamma > 0.0))
            *gamma = std::atof(name.c_str() + 14);
        return *gamma > 0.0 ? transfer::gamma : transfer::unsupported;
    }
    return transfer::unsupported;
}

dr_status read_linear(const char *path, size_t max_bytes, dr_float_image *out,
                      dr_error *err)
{
    // Ask for the stored colour values, not alpha-premultiplied ones: we
    // drop alpha, so premultiplying would darken every translucent texel.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    // Only the reader of the file's extension: ImageInput::open would try
    // every other format's reader on a file its own reader refuses, which
    // takes a quarter of a second and hands a damaged file to thirty
    // parsers instead of one.
    const char *dot = std::strrchr(path, '.');
    const char *slash = std::strrchr(path, '/');
    if (!dot || (slash && dot < slash) || !dot[1])
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: no file extension to choose an image reader by",
                            path);
    auto in = OIIO::ImageInput::create(dot + 1, false, &config);
    if (!in)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: OpenImageIO has no reader for \"%s\" files: %s",
                            path, dot + 1, oiio_message("").c_str());
    OIIO::ImageSpec opened;
    if (!in->open(path, opened, config))
        return dr_error_set(err, DR_ERR_IO, "%s: cannot read the image: %s",
                            path, oiio_message(in->geterror()).c_str());
    const OIIO::ImageSpec &spec = in->spec();
    const int channels = spec.nchannels;
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 ||
        channels <= 0)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: unusable image layout %dx%dx%d with %d "
                            "channels", path, spec.width, spec.height,
                            spec.depth, channels);
    double gamma = 0.0;
    transfer tf = choose_transfer(spec, &gamma);
    if (tf == transfer::unsupported)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: colour space \"%s\" is not one dropref can "
                            "linearise (sRGB, Rec709, linear, GammaCorrected)", path,
                            spec.get_string_attribute("oiio:ColorSpace")
                                .c_str());
    // The declared size, before anything is allocated for it: the pixels
    // as read (all channels) and the RGB result.
    const size_t pixels = (size_t)spec.width * (size_t)spec.height;
    const size_t floats = (size_t)channels + 3;
    if (pixels > max_bytes / sizeof(float) / floats)
        return dr_error_set(err, DR_ERR_NOMEM,
                            "%s: %dx%d pixels x %d channels need %.0f bytes as float, "
                            "more than the bound of %zu bytes",
                            path, spec.width, spec.height, channels,
                            (double)pixels * (double)floats * sizeof(float),
                            max_bytes);
    // The buffers are left uninitialised (new T[], not a std::vector): a
    // read that succeeds writes every element, and one that fails is
    // thrown away. Zeroing them would cost the whole declared size even for
    // a file that ends after its header (216 MB for a 53-byte HDR that
    // declares 3000x3000 pixels); uninitialised, only the pages the reader
    // reaches are touched.
    std::unique_ptr<float[]> all(new float[pixels * (size_t)channels]);
    // Scanline files are read in their own format and converted here:
    // read_image stages every read through a 64 MiB buffer, whatever the
    // image's size. (Tiled files, and channels of different formats, go
    // through read_image.)
    bool ok;
    if (spec.channelformats.empty() && spec.tile_width == 0) {
        std::unique_ptr<unsigned char[]> native(
            new unsigned char[pixels * (size_t)channels * spec.format.size()]);
        ok = in->read_native_scanlines(0, 0, spec.y, spec.y + spec.height, spec.z,
                                       0, channels, native.get()) &&
             OIIO::convert_image(channels, spec.width, spec.height, 1, native.get(),
                                 spec.format, OIIO::AutoStride, OIIO::AutoStride,
                                 OIIO::AutoStride, all.get(), OIIO::TypeDesc::FLOAT,
                                 OIIO::AutoStride, OIIO::AutoStride, OIIO::AutoStride);
    } else {
        ok = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, all.get());
    }
    if (!ok)
        return dr_error_set(err, DR_ERR_PARSE, "%s: reading pixels failed: %s",
                            path, oiio_message(in->geterror()).c_str());
    in->close();

    float *rgb = (float *)std::malloc(pixels * 3 * sizeof(float));
    if (!rgb)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    for (size_t p = 0; p < pixels; p++) {
        const float *src = &all[p * (size_t)channels];
        for (int c = 0; c < 3; c++) {
            double v = (double)src[channels >= 3 ? c : 0];
            if (tf == transfer::srgb)
                v = srgb_decode(v);
            else if (tf == transfer::rec709)
                v = rec709_decode(v);
            else if (tf == transfer::gamma)
                v = v > 0.0 ? std::pow(v, gamma) : v;
            rgb[p * 3 + (size_t)c] = (float)v;
        }
    }
    out->width = spec.width;
    out->height = spec.height;
    out->rgb = rgb;
    return DR_OK;
}

} // namespace

extern "C" DR_OIIO_EXPORT dr_status dr_oiio_image_read_linear(const char *path,
                                          size_t max_bytes, dr_float_image *out,
                                          dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_image_read_linear: out is NULL");
    out->width = 0;
    out->height = 0;
    out->rgb = nullptr;
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_image_read_linear: empty path");
    try {
        return read_linear(path, max_bytes, out, err);
    } catch (const std::bad_alloc &) {
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", path);
    } catch (const std::exception &e) {
        return dr_error_set(err, DR_ERR_BACKEND, "%s: OpenImageIO: %s", path,
                            e.what());
    } catch (...) {
        return dr_error_set(err, DR_ERR_BACKEND,
                            "%s: OpenImageIO threw an unknown exception", path);
    }
}

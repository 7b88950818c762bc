/* embree_status.c — Embree's pending error as a dr_error, and the build
 * quality mapping: what tracer.c and the geometry files share. */
#include <stdio.h>

#include "embree_status.h"

const char *dr_trace_embree_error_name(int code)
{
    switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
    default: return "error";
    }
}

dr_status dr_trace_check_embree(dr_tracer *tracer, const char *what, dr_error *err)
{
    enum RTCError code = rtcGetDeviceError(tracer->device);
    if (code == RTC_ERROR_NONE && !atomic_flag_test_and_set(&tracer->log.error_claimed)) {
        atomic_flag_clear(&tracer->log.error_claimed);
        return DR_OK;
    }
    /* The error callback's message is more specific than the code. */
    if (tracer->log.error_message[0] != '\0')
        return dr_error_set(err, DR_ERR_BACKEND, "%s: Embree %s: %s", what,
                            dr_trace_embree_error_name(tracer->log.error_code),
                            tracer->log.error_message);
    return dr_error_set(err, DR_ERR_BACKEND, "%s: Embree %s", what,
                        dr_trace_embree_error_name((int)code));
}

enum RTCBuildQuality dr_trace_build_quality(dr_build_quality quality)
{
    switch (quality) {
    case DR_BUILD_QUALITY_LOW: return RTC_BUILD_QUALITY_LOW;
    case DR_BUILD_QUALITY_HIGH: return RTC_BUILD_QUALITY_HIGH;
    case DR_BUILD_QUALITY_DEFAULT:
    case DR_BUILD_QUALITY_MEDIUM:
    default: return RTC_BUILD_QUALITY_MEDIUM;
    }
}


/* cli_render_report.c — what `dropref render` tells the user at the end:
 * the summary, from the library's data (dr_stats), never from a backend's
 * own structures. */
#include "cli_render_report.h"

#include <stdio.h>
#include <string.h>

static double num(const dr_stats *s, const char *key) { return dr_stats_number_or(s, key, 0.0); }

void cli_render_print_summary(const char *out_path, const dr_stats *s, FILE *out)
{
    const char *options = dr_stats_text(s, "render.options");
    printf("wrote %s: %.0fx%.0f, %.0f spp, backend %s%s%s%s, %.0f thread%s\n", out_path,
           num(s, "render.width"), num(s, "render.height"), num(s, "render.spp"),
           dr_stats_text(s, "render.backend"), options && *options ? " (" : "",
           options ? options : "", options && *options ? ")" : "", num(s, "render.threads"),
           num(s, "render.threads") == 1.0 ? "" : "s");
    double v;
    if (dr_stats_number(s, "render.build_seconds", &v))
        fprintf(out, "  droplets %.0f, triangles %.0f, BVH build %.3f s, Embree peak memory %.1f MiB\n",
                num(s, "render.droplets"), num(s, "render.triangles"), v,
                num(s, "render.embree_peak_bytes") / (1 << 20));
    double seconds = num(s, "render.seconds");
    if (dr_stats_number(s, "mpi.wall_seconds", &v))
        seconds = v;
    fprintf(out, "  render %.3f s", seconds);
    if (dr_stats_number(s, "render.rays", &v) && seconds > 0.0)
        fprintf(out, ", %.3g rays/s", v / seconds);
    fprintf(out, ", image %.1f MiB, peak memory %.1f MiB\n", num(s, "render.image_bytes") / (1 << 20),
            num(s, "command.peak_rss_bytes") / (1 << 20));
    const char *renderer = dr_stats_text(s, "gl.renderer");
    if (renderer) {
        fprintf(out, "  GL: %s, %s\n", renderer, dr_stats_text(s, "gl.version"));
        fprintf(out, "  passes %.0f, peels drawn %.0f of %.0f (%.0f shaded), kept after culling %.0f",
                num(s, "gl.passes"), num(s, "gl.layers"), num(s, "render.layers"),
                num(s, "gl.shaded_layers"), num(s, "gl.kept_after_cull"));
        const double *kept;
        size_t n = dr_stats_numbers(s, "gl.kept_after_cascade", &kept);
        for (size_t k = 1; k < n; k++)
            fprintf(out, k == 1 ? ", per layer %.0f" : " %.0f", kept[k]);
        const char *geometry = dr_stats_text(s, "gl.geometry");
        if (geometry && strcmp(geometry, "impostor") == 0)
            fputs("\n  geometry: impostor (one quad per droplet, ray-cast)\n", out);
        else
            fprintf(out, "\n  tessellation levels %.0f..%.0f (cap %.0f), bound broken at the cap "
                         "for %.0f droplets\n",
                    num(s, "gl.level_min"), num(s, "gl.level_max"), num(s, "gl.level_cap"),
                    num(s, "gl.bound_broken"));
        fprintf(out, "  ms: setup %.1f, opaque %.1f, cull %.1f, cascade %.1f, draw %.1f (",
                num(s, "gl.setup_ms"), num(s, "gl.opaque_ms"), num(s, "gl.cull_ms"),
                num(s, "gl.cascade_ms"), num(s, "gl.draw_total_ms"));
        const double *draw;
        n = dr_stats_numbers(s, "gl.draw_ms", &draw);
        for (size_t k = 0; k < n; k++)
            fprintf(out, "%s%.1f", k ? " " : "", draw[k]);
        fprintf(out, "), readback %.1f, composite %.1f, total %.1f\n", num(s, "gl.readback_ms"),
                num(s, "gl.composite_ms"), num(s, "gl.total_ms"));
    }
    if (dr_stats_number(s, "physical.paths", &v))
        fprintf(out, "  physical: %.0f spp in %.0f round%s, relative noise %.4g, %.0f paths, %.0f sun "
                     "connections (%.0f light paths)\n",
                num(s, "render.spp"), num(s, "render.rounds"),
                num(s, "render.rounds") == 1.0 ? "" : "s", num(s, "render.relative_noise"), v,
                num(s, "physical.connections"), num(s, "physical.connection_paths"));
    if (dr_stats_number(s, "render.splat_seconds", &v))
        fprintf(out, "  camera connections: %.0f solved, %.0f paths splatted, %.3f CPU s over the "
                     "threads (%.3g connections per CPU s)\n",
                num(s, "physical.camera_connections"), num(s, "physical.camera_paths"), v,
                v > 0.0 ? num(s, "physical.camera_connections") / v : 0.0);
    if (dr_stats_number(s, "mpi.ranks", &v))
        fprintf(out, "  MPI: %.0f ranks, %.0f tiles of %.0f rows: tiles %.3f s, gather %.3f s "
                     "(%.1f MiB)\n",
                v, num(s, "mpi.tiles"), num(s, "mpi.tile_rows"), num(s, "mpi.tiles_seconds"),
                num(s, "mpi.gather_seconds"), num(s, "mpi.gather_bytes") / (1 << 20));
    const double *tiles, *rows, *render, *setup;
    size_t ranks = dr_stats_numbers(s, "mpi.rank_tiles", &tiles);
    const char *host = dr_stats_text(s, "mpi.rank_hosts");
    if (ranks == dr_stats_numbers(s, "mpi.rank_rows", &rows) &&
        ranks == dr_stats_numbers(s, "mpi.rank_render_seconds", &render) &&
        ranks == dr_stats_numbers(s, "mpi.rank_setup_seconds", &setup))
        for (size_t r = 0; r < ranks; r++) {
            size_t len = host ? strcspn(host, ",") : 0;
            fprintf(out, "    rank %zu on %.*s: %.0f tiles, %.0f rows, render %.3f s (set-up %.3f s)\n",
                    r, (int)len, host ? host : "", tiles[r], rows[r], render[r], setup[r]);
            if (host)
                host = host[len] ? host + len + 1 : host + len;
        }
}

void cli_render_print_times(const dr_stats *s, FILE *out)
{
    fprintf(out,
            "  seconds: scene %.3f, render call %.3f (pixels %.3f), write %.3f, command %.3f\n",
            num(s, "command.scene_seconds"), num(s, "command.render_seconds"),
            dr_stats_number_or(s, "render.pixel_seconds", num(s, "render.seconds")),
            num(s, "command.write_seconds"), num(s, "command.seconds"));
}

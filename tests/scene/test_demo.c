/* test_demo.c — the built-in scene frames its splash: droplets projected with
 * a pinhole written out here (not dr_camera_project) land in the image, the
 * splash covers a good part of the frame, the tyre is in view, and the demo's
 * JSON text loads to the same scene (same hash). */
#include "dropref/dr_scene.h"
#include "harness.h"
#include "scene_test_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A pinhole from first principles: the point in the camera frame, divided by
 * depth, scaled by the half-height of the view at unit depth. */
static int pinhole(const dr_camera *c, dr_vec3 p, double *px, double *py)
{
    double fx = c->look_at.x - c->position.x, fy = c->look_at.y - c->position.y,
           fz = c->look_at.z - c->position.z;
    double fl = sqrt(fx * fx + fy * fy + fz * fz);
    fx /= fl, fy /= fl, fz /= fl;
    double rx = fy * c->up.z - fz * c->up.y, ry = fz * c->up.x - fx * c->up.z,
           rz = fx * c->up.y - fy * c->up.x;
    double rl = sqrt(rx * rx + ry * ry + rz * rz);
    rx /= rl, ry /= rl, rz /= rl;
    double ux = ry * fz - rz * fy, uy = rz * fx - rx * fz, uz = rx * fy - ry * fx;
    double dx = p.x - c->position.x, dy = p.y - c->position.y, dz = p.z - c->position.z;
    double depth = dx * fx + dy * fy + dz * fz;
    if (depth <= c->near_plane)
        return 0;
    double half = tan(c->fov_y_degrees * 3.14159265358979323846 / 360.0);
    double aspect = (double)c->width / (double)c->height;
    double sx = (dx * rx + dy * ry + dz * rz) / depth / (half * aspect);
    double sy = (dx * ux + dy * uy + dz * uz) / depth / half;
    *px = (sx + 1) / 2 * c->width;
    *py = (1 - sy) / 2 * c->height;
    return 1;
}

static void check_framing(const dr_scene_data *d, const char *label)
{
    char name[160];
    const dr_camera *c = &d->camera;
    size_t inside = 0;
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    double radius_px_sum = 0;
    for (size_t i = 0; i < d->droplet_count; i++) {
        double px, py;
        if (!pinhole(c, d->droplets[i].center, &px, &py))
            continue;
        if (px >= 0 && px < c->width && py >= 0 && py < c->height) {
            inside++;
            lo_x = fmin(lo_x, px);
            hi_x = fmax(hi_x, px);
            lo_y = fmin(lo_y, py);
            hi_y = fmax(hi_y, py);
            double dx = d->droplets[i].center.x - c->position.x,
                   dy = d->droplets[i].center.y - c->position.y,
                   dz = d->droplets[i].center.z - c->position.z;
            double dist = sqrt(dx * dx + dy * dy + dz * dz);
            double half = tan(c->fov_y_degrees * 3.14159265358979323846 / 360.0);
            radius_px_sum += d->droplets[i].radius / dist / half * c->height / 2;
        }
    }
    double frac = (double)inside / (double)d->droplet_count;
    printf("%s: %zu of %zu droplets inside %ux%u (%.2f%%), spread over x [%.0f, %.0f] y [%.0f, "
           "%.0f] px, mean radius %.2f px\n",
           label, inside, d->droplet_count, c->width, c->height, 100 * frac, lo_x, hi_x, lo_y,
           hi_y, inside ? radius_px_sum / (double)inside : 0.0);
    snprintf(name, sizeof name, "%s: 1 - fraction of droplets in the image", label);
    th_measure_le(name, 1 - frac, 0.10);
    snprintf(name, sizeof name, "%s: 1 - splash width / image width", label);
    th_measure_le(name, 1 - (hi_x - lo_x) / c->width, 0.70);
    snprintf(name, sizeof name, "%s: 1 - splash height / image height", label);
    th_measure_le(name, 1 - (hi_y - lo_y) / c->height, 0.70);
    /* The tyre (a torus object) is in view. */
    int tyre_seen = 0;
    for (size_t k = 0; k < d->object_count; k++) {
        if (d->objects[k].kind != DR_OBJECT_TYRE)
            continue;
        const dr_mesh *m = &d->objects[k].mesh;
        size_t in = 0;
        for (size_t v = 0; v < m->vertex_count; v++) {
            dr_vec3 p = {m->positions[3 * v], m->positions[3 * v + 1], m->positions[3 * v + 2]};
            double px, py;
            in += pinhole(c, p, &px, &py) && px >= 0 && px < c->width && py >= 0 && py < c->height;
        }
        tyre_seen = in == m->vertex_count;
    }
    th_check(tyre_seen, "%s: the tyre is not entirely in the frame", label);
}

int main(void)
{
    dr_scene *sc = NULL;
    dr_error err;
    if (!th_check(dr_scene_demo(NULL, &sc, &err) == DR_OK, "demo: %s", err.message))
        return th_finish("scene_demo");
    const dr_scene_data *d = dr_scene_get(sc);
    th_check(d->droplet_count == 200000 && d->camera.width == 1280 && d->camera.height == 720 &&
                 d->effects == DR_EFFECT_ALL && d->environment.type == DR_ENVIRONMENT_SKY,
             "demo defaults differ (%zu droplets, %ux%u)", d->droplet_count, d->camera.width,
             d->camera.height);
    check_framing(d, "demo 1280x720");

    /* The demo's text in a file loads to the same scene. */
    char *json = NULL;
    tu_dir dir;
    if (dr_scene_demo_json(NULL, &json, &err) == DR_OK && tu_dir_create(&dir)) {
        tu_write_text(&dir, "demo.json", json);
        char path[1024];
        snprintf(path, sizeof path, "%s/demo.json", dir.path);
        dr_scene *again = NULL;
        dr_status s = dr_scene_load(path, NULL, &again, &err);
        th_check(s == DR_OK && dr_scene_get(again)->hash == d->hash,
                 "demo text from a file gives another scene: %s", s ? err.message : "hash differs");
        dr_scene_destroy(again);
        tu_dir_remove(&dir);
    }
    free(json);
    dr_scene_destroy(sc);

    /* Overrides: another size, count and seed. */
    dr_scene_demo_desc desc = {640, 480, 100000, 99};
    dr_scene *small = NULL;
    if (th_check(dr_scene_demo(&desc, &small, &err) == DR_OK, "demo 640x480: %s", err.message)) {
        const dr_scene_data *s = dr_scene_get(small);
        th_check(s->droplet_count == 100000 && s->camera.width == 640 && s->camera.height == 480,
                 "demo overrides ignored");
        check_framing(s, "demo 640x480");
    }
    dr_scene_destroy(small);
    return th_finish("scene_demo");
}

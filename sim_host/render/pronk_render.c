/* pronk_render - offscreen MuJoCo 2.2 renderer of a jump: reads a frame script (text, one
 * record per line, written by train/analysis/render.py) and writes raw RGB24 frames to
 * stdout (top row first), which the caller pipes into ffmpeg.  The scene is built by the sim
 * core (pks_create: the robot MJCF, the ground and the platform box of a step jump), so a
 * rendered step jump shows the same box the jump was flown on.
 *
 * Records (whitespace separated; '|' in text = line break):
 *   robot NAME                                   go1 | aliengo (before the first frame)
 *   scene KIND H X Y YAW SX SY                   pks_scene_t number, platform (world) [m, rad]
 *   size W H                                     frame size [px]
 *   grid X0 X1 Y0 Y1 STEP                        ground lines every STEP m (bold every 5th)
 *   title TEXT                                   overlay, top right
 *   geom FROM TYPE S0 S1 S2 X Y Z R G B A        marker from tick FROM on: sphere (radius), box
 *                                                (half sizes), cylinder (radius, half height, 0)
 *   line FROM WIDTH X0 Y0 Z0 X1 Y1 Z1 R G B A    line marker [px wide] from tick FROM on
 *   frame TICK LX LY LZ AZ EL DIST X Y Z QW QX QY QZ Q0..Q11 TEXT
 *        camera look-at, azimuth, elevation [deg], distance [m]; base pose; joint angles
 *        (FR FL RR RL x hip thigh calf); TEXT overlay, top left
 * Options: --script FILE (default stdin), --model-dir DIR, --save-xml PATH (write the scene
 * MJCF the sim core compiled and exit: for MuJoCo's interactive viewer).
 * GL: EGL on Mesa's surfaceless platform (software llvmpipe; no display, no X server). */
#define _GNU_SOURCE
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pks_sim.h"

#define MAX_MARKERS       4096
#define MAX_SCENE_GEOMS   10000
#define LINE_LEN          4096
#define GRID_Z            0.0015  /* ground lines just above the plane [m] */
#define GRID_PX           1.0     /* line width [px]; every 5th line twice as wide */
#define HEADLIGHT_AMBIENT 0.45f
#define HEADLIGHT_DIFFUSE 0.55f

typedef struct {
    long from;
    int type;        /* mjtGeom; mjGEOM_LINE for lines */
    double size[3], a[3], b[3];
    float rgba[4];
} marker_t;

typedef struct {
    char robot[32], model_dir[512], save_xml[512], title[512];
    pks_config_t cfg;
    int width, height, have_scene;
    marker_t mk[MAX_MARKERS];
    int nmk;
} render_t;

/* ---------------------------------------------------------------- GL context (EGL) */
static int egl_context(void) {
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    EGLDisplay dpy = get_display ? get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL)
                                 : eglGetDisplay(EGL_DEFAULT_DISPLAY);
    EGLint major, minor, n;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) return -1;
    const EGLint attr[] = {EGL_SURFACE_TYPE,
                           EGL_PBUFFER_BIT,
                           EGL_RENDERABLE_TYPE,
                           EGL_OPENGL_BIT,
                           EGL_RED_SIZE,
                           8,
                           EGL_GREEN_SIZE,
                           8,
                           EGL_BLUE_SIZE,
                           8,
                           EGL_ALPHA_SIZE,
                           8,
                           EGL_DEPTH_SIZE,
                           24,
                           EGL_NONE};
    EGLConfig cfg;
    if (!eglChooseConfig(dpy, attr, &cfg, 1, &n) || n < 1) return -2;
    if (!eglBindAPI(EGL_OPENGL_API)) return -3;
    EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, NULL);
    if (ctx == EGL_NO_CONTEXT) return -4;
    return eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx) ? 0 : -5;
}

/* ---------------------------------------------------------------- script parsing */
static int geom_type(const char *s) {
    if (!strcmp(s, "sphere")) return mjGEOM_SPHERE;
    if (!strcmp(s, "cylinder")) return mjGEOM_CYLINDER;
    if (!strcmp(s, "box")) return mjGEOM_BOX;
    return -1;
}

static void text_arg(const char *line, int skip, char *out, size_t len) {
    const char *p = line;
    for (int i = 0; i < skip && p; ++i) {
        p += strspn(p, " \t");
        p += strcspn(p, " \t");
    }
    p += strspn(p, " \t");
    snprintf(out, len, "%s", p);
    out[strcspn(out, "\n")] = 0;
    for (char *c = out; *c; ++c)
        if (*c == '|') *c = '\n';
}

static int parse_marker(render_t *r, const char *line, int is_line) {
    if (r->nmk >= MAX_MARKERS) return -1;
    marker_t *m = &r->mk[r->nmk];
    char type[32];
    int n;
    if (is_line) {
        m->type = mjGEOM_LINE;
        n = sscanf(line, "line %ld %lf %lf %lf %lf %lf %lf %lf %f %f %f %f", &m->from, &m->size[0], &m->a[0],
                   &m->a[1], &m->a[2], &m->b[0], &m->b[1], &m->b[2], &m->rgba[0], &m->rgba[1], &m->rgba[2],
                   &m->rgba[3]);
        if (n != 12) return -1;
    } else {
        n = sscanf(line, "geom %ld %31s %lf %lf %lf %lf %lf %lf %f %f %f %f", &m->from, type, &m->size[0],
                   &m->size[1], &m->size[2], &m->a[0], &m->a[1], &m->a[2], &m->rgba[0], &m->rgba[1],
                   &m->rgba[2], &m->rgba[3]);
        m->type = geom_type(type);
        if (n != 12 || m->type < 0) return -1;
    }
    r->nmk++;
    return 0;
}

static void add_line(render_t *r, long from, double w, double x0, double y0, double x1, double y1,
                     float grey) {
    if (r->nmk >= MAX_MARKERS) return;
    marker_t m = {from, mjGEOM_LINE, {w, 0, 0}, {x0, y0, GRID_Z}, {x1, y1, GRID_Z}, {grey, grey, grey, 1}};
    r->mk[r->nmk++] = m;
}

static int parse_grid(render_t *r, const char *line) {
    double x0, x1, y0, y1, st;
    if (sscanf(line, "grid %lf %lf %lf %lf %lf", &x0, &x1, &y0, &y1, &st) != 5 || st <= 0) return -1;
    long i0 = (long)(x0 / st), i1 = (long)(x1 / st), j0 = (long)(y0 / st), j1 = (long)(y1 / st);
    for (long i = i0; i <= i1; ++i)
        add_line(r, 0, i % 5 ? GRID_PX : 2 * GRID_PX, i * st, y0, i * st, y1, i % 5 ? 0.6f : 0.35f);
    for (long j = j0; j <= j1; ++j)
        add_line(r, 0, j % 5 ? GRID_PX : 2 * GRID_PX, x0, j * st, x1, j * st, j % 5 ? 0.6f : 0.35f);
    return 0;
}

/* One header record; returns 1 for a frame record, 0 for others, -1 on a bad record. */
static int parse_header(render_t *r, const char *line) {
    char key[16] = "";
    if (sscanf(line, "%15s", key) != 1 || key[0] == '#') return 0;
    if (!strcmp(key, "frame")) return 1;
    if (!strcmp(key, "robot")) return sscanf(line, "robot %31s", r->robot) == 1 ? 0 : -1;
    if (!strcmp(key, "size")) return sscanf(line, "size %d %d", &r->width, &r->height) == 2 ? 0 : -1;
    if (!strcmp(key, "title")) {
        text_arg(line, 1, r->title, sizeof r->title);
        return 0;
    }
    if (!strcmp(key, "geom")) return parse_marker(r, line, 0);
    if (!strcmp(key, "line")) return parse_marker(r, line, 1);
    if (!strcmp(key, "grid")) return parse_grid(r, line);
    if (!strcmp(key, "scene")) {
        int kind;
        pks_config_t *c = &r->cfg;
        r->have_scene = 1;
        if (sscanf(line, "scene %d %lf %lf %lf %lf %lf %lf", &kind, &c->platform_h, &c->platform_xy[0],
                   &c->platform_xy[1], &c->platform_yaw, &c->platform_size[0], &c->platform_size[1]) != 7)
            return -1;
        c->scene = (pks_scene_t)kind;
        return 0;
    }
    return -1;
}

/* ---------------------------------------------------------------- drawing */
typedef struct {
    mjModel *m;
    mjData *d;
    mjvCamera cam;
    mjvOption opt;
    mjvScene scn;
    mjrContext con;
    int qadr[12];
    unsigned char *rgb;
} view_t;

static int view_open(view_t *v, render_t *r) {
    char err[512];
    r->cfg.robot = r->robot;
    r->cfg.model_dir = r->model_dir;
    r->cfg.settle_ticks = 0;
    pks_sim_t *s = pks_create(&r->cfg, err, sizeof err);
    if (!s) {
        fprintf(stderr, "pronk_render: %s\n", err);
        return -1;
    }
    if (r->save_xml[0]) {
        int ok = mj_saveLastXML(r->save_xml, pks_mj_model(s), err, sizeof err);
        pks_destroy(s);
        if (!ok) fprintf(stderr, "pronk_render: %s\n", err);
        return ok ? 1 : -1;
    }
    v->m = mj_copyModel(NULL, pks_mj_model(s));
    pks_destroy(s);
    v->d = mj_makeData(v->m);
    static const char *legs[4] = {"FR", "FL", "RR", "RL"}, *jn[3] = {"hip", "thigh", "calf"};
    for (int i = 0; i < 12; ++i) {
        char name[64];
        snprintf(name, sizeof name, "%s_%s_joint", legs[i / 3], jn[i % 3]);
        int id = mj_name2id(v->m, mjOBJ_JOINT, name);
        if (id < 0) {
            fprintf(stderr, "pronk_render: model has no joint %s\n", name);
            return -1;
        }
        v->qadr[i] = v->m->jnt_qposadr[id];
    }
    v->m->vis.global.offwidth = r->width;
    v->m->vis.global.offheight = r->height;
    v->m->vis.quality.offsamples = 4;
    for (int i = 0; i < 3; ++i) { /* brighter headlight: the models carry no lights */
        v->m->vis.headlight.ambient[i] = HEADLIGHT_AMBIENT;
        v->m->vis.headlight.diffuse[i] = HEADLIGHT_DIFFUSE;
    }
    mjv_defaultCamera(&v->cam);
    mjv_defaultOption(&v->opt);
    mjv_defaultScene(&v->scn);
    mjr_defaultContext(&v->con);
    mjv_makeScene(v->m, &v->scn, MAX_SCENE_GEOMS);
    mjr_makeContext(v->m, &v->con, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &v->con);
    if (v->con.currentBuffer != mjFB_OFFSCREEN) {
        fprintf(stderr, "pronk_render: no offscreen buffer\n");
        return -1;
    }
    v->rgb = malloc((size_t)3 * r->width * r->height);
    return v->rgb ? 0 : -1;
}

static void draw_markers(view_t *v, const render_t *r, long tick) {
    static const mjtNum eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int i = 0; i < r->nmk && v->scn.ngeom < v->scn.maxgeom; ++i) {
        const marker_t *mk = &r->mk[i];
        if (tick < mk->from) continue;
        mjvGeom *g = &v->scn.geoms[v->scn.ngeom++];
        if (mk->type == mjGEOM_LINE) {
            mjv_initGeom(g, mjGEOM_LINE, NULL, NULL, NULL, mk->rgba);
            mjv_makeConnector(g, mjGEOM_LINE, mk->size[0], mk->a[0], mk->a[1], mk->a[2], mk->b[0], mk->b[1],
                              mk->b[2]);
        } else {
            mjv_initGeom(g, mk->type, mk->size, mk->a, eye, mk->rgba);
        }
        g->category = mjCAT_DECOR;
    }
}

/* Render one frame record into v->rgb (top row first). */
static int draw_frame(view_t *v, const render_t *r, const char *line) {
    long tick;
    double c[6], p[7], q[12];
    char text[512];
    int n = sscanf(
        line,
        "frame %ld %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf "
        "%lf %lf %lf %lf",
        &tick, &c[0], &c[1], &c[2], &c[3], &c[4], &c[5], &p[0], &p[1], &p[2], &p[3], &p[4], &p[5], &p[6],
        &q[0], &q[1], &q[2], &q[3], &q[4], &q[5], &q[6], &q[7], &q[8], &q[9], &q[10], &q[11]);
    if (n != 26) return -1;
    text_arg(line, 27, text, sizeof text);
    for (int i = 0; i < 7; ++i) v->d->qpos[i] = p[i];
    for (int i = 0; i < 12; ++i) v->d->qpos[v->qadr[i]] = q[i];
    mj_kinematics(v->m, v->d);
    for (int i = 0; i < 3; ++i) v->cam.lookat[i] = c[i];
    v->cam.azimuth = c[3];
    v->cam.elevation = c[4];
    v->cam.distance = c[5];
    mjv_updateScene(v->m, v->d, &v->opt, NULL, &v->cam, mjCAT_ALL, &v->scn);
    draw_markers(v, r, tick);
    mjrRect vp = {0, 0, r->width, r->height};
    mjr_render(vp, &v->scn, &v->con);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, text, NULL, &v->con);
    if (r->title[0]) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, vp, r->title, NULL, &v->con);
    mjr_readPixels(v->rgb, NULL, vp, &v->con);
    return 0;
}

static int write_flipped(const unsigned char *rgb, int w, int h) {
    size_t row = (size_t)3 * w;
    for (int y = h - 1; y >= 0; --y)
        if (fwrite(rgb + row * y, 1, row, stdout) != row) return -1;
    return 0;
}

/* ---------------------------------------------------------------- main */
static int parse_args(render_t *r, int argc, char **argv, FILE **in) {
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--script") && val) {
            *in = fopen(val, "r");
            if (!*in) return -1;
        } else if (!strcmp(a, "--model-dir") && val) {
            snprintf(r->model_dir, sizeof r->model_dir, "%s", val);
        } else if (!strcmp(a, "--save-xml") && val) {
            snprintf(r->save_xml, sizeof r->save_xml, "%s", val);
        } else {
            fprintf(stderr, "usage: pronk_render [--script FILE] [--model-dir DIR] [--save-xml PATH]\n");
            return -1;
        }
        ++i;
    }
    return 0;
}

int main(int argc, char **argv) {
    static render_t r;
    static view_t v;
    static char line[LINE_LEN];
    FILE *in = stdin;
    pks_config_default(&r.cfg);
    snprintf(r.robot, sizeof r.robot, "go1");
    snprintf(r.model_dir, sizeof r.model_dir, "sim_host/models");
    r.width = 640;
    r.height = 360;
    if (parse_args(&r, argc, argv, &in)) return 2;
    int opened = 0, frames = 0, rc;
    while (fgets(line, sizeof line, in)) {
        if ((rc = parse_header(&r, line)) < 0) {
            fprintf(stderr, "pronk_render: bad record: %s", line);
            return 2;
        }
        if (rc == 0) continue;
        if (!opened) {
            if (!r.save_xml[0] && egl_context()) {
                fprintf(stderr, "pronk_render: no EGL context (Mesa surfaceless)\n");
                return 1;
            }
            if ((rc = view_open(&v, &r)) != 0) return rc > 0 ? 0 : 1;
            opened = 1;
        }
        if (draw_frame(&v, &r, line) || write_flipped(v.rgb, r.width, r.height)) {
            fprintf(stderr, "pronk_render: frame %d failed\n", frames);
            return 1;
        }
        frames++;
    }
    if (r.save_xml[0] && !opened) return view_open(&v, &r) > 0 ? 0 : 1;
    fprintf(stderr, "pronk_render: %d frames %dx%d\n", frames, r.width, r.height);
    return 0;
}

/* A minimal FMI 2.0 Co-Simulation master in portable C: the paper's closed loop (Section IV-A) of
 * QuadrotorAttitude and UsdeSmcController in the canonical order of design.md section 3, one line of
 * outputs per communication point. Built twice by tests/python/test_win64.py, natively (gcc, loading the
 * linux64 .so files) and for Windows (x86_64-w64-mingw32-gcc, loading the win64 DLLs under wine64), so
 * that the two platforms' binaries run the very same master and their outputs can be compared.
 *
 * usage: master OUT.csv DURATION STEP PLANT_LIB PLANT_GUID CTRL_LIB CTRL_GUID RESOURCE_URI
 *               PLANT_OUT PLANT_IN CTRL_IN CTRL_M
 * The last four are comma-separated value references (from modelDescription.xml):
 *   PLANT_OUT  phi, theta, psi, p, q, r of the plant (6)
 *   PLANT_IN   M_x, M_y, M_z, D_x, D_y, D_z of the plant (6)
 *   CTRL_IN    phi, theta, psi, p, q, r, then the command and its two derivatives (15)
 *   CTRL_M     M_x, M_y, M_z of the controller (3)
 * Each CSV line: t, the plant outputs, the controller torque M at t (17 significant digits). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#define OPEN(path) ((void *)LoadLibraryA(path))
#define SYM(lib, name) ((void *)GetProcAddress((HMODULE)(lib), name))
#else
#include <dlfcn.h>
#define OPEN(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYM(lib, name) dlsym(lib, name)
#endif

typedef void *Component;
typedef unsigned int VR;
typedef int Status; /* fmi2OK = 0, fmi2Warning = 1 */
typedef void (*Logger)(void *, const char *, Status, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, Status);
    void *environment;
} Callbacks;

typedef struct {
    Component (*instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int);
    Status (*setup)(Component, int, double, double, int, double);
    Status (*enter_init)(Component);
    Status (*exit_init)(Component);
    Status (*get_real)(Component, const VR *, size_t, double *);
    Status (*set_real)(Component, const VR *, size_t, const double *);
    Status (*do_step)(Component, double, double, int);
    Status (*terminate)(Component);
    void (*free_instance)(Component);
    Component c;
    const char *name;
} Fmu;

static void logger(void *env, const char *instance, Status status, const char *category, const char *message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %d %s] ", instance, status, category);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static void fail(const char *what, const char *detail) {
    fprintf(stderr, "master: %s %s\n", what, detail);
    exit(1);
}

static void *sym(void *lib, const char *name) {
    void *f = SYM(lib, name);
    if (!f) fail("missing symbol", name);
    return f;
}

static void check(Status s, const Fmu *f, const char *call) {
    if (s > 1) { /* anything worse than fmi2Warning */
        fprintf(stderr, "master: %s of %s returned status %d\n", call, f->name, s);
        exit(1);
    }
}

static void load(Fmu *f, const char *name, const char *path, const char *guid, const char *uri, const Callbacks *cb) {
    void *lib = OPEN(path);
    if (!lib) fail("cannot load", path);
    f->name = name;
    f->instantiate = (Component(*)(const char *, int, const char *, const char *, const Callbacks *, int, int))sym(lib, "fmi2Instantiate");
    f->setup = (Status(*)(Component, int, double, double, int, double))sym(lib, "fmi2SetupExperiment");
    f->enter_init = (Status(*)(Component))sym(lib, "fmi2EnterInitializationMode");
    f->exit_init = (Status(*)(Component))sym(lib, "fmi2ExitInitializationMode");
    f->get_real = (Status(*)(Component, const VR *, size_t, double *))sym(lib, "fmi2GetReal");
    f->set_real = (Status(*)(Component, const VR *, size_t, const double *))sym(lib, "fmi2SetReal");
    f->do_step = (Status(*)(Component, double, double, int))sym(lib, "fmi2DoStep");
    f->terminate = (Status(*)(Component))sym(lib, "fmi2Terminate");
    f->free_instance = (void (*)(Component))sym(lib, "fmi2FreeInstance");
    f->c = f->instantiate(name, 1 /* fmi2CoSimulation */, guid, uri, cb, 0, 0);
    if (!f->c) fail("fmi2Instantiate failed for", name);
    check(f->setup(f->c, 0, 0.0, 0.0, 0, 0.0), f, "fmi2SetupExperiment");
    check(f->enter_init(f->c), f, "fmi2EnterInitializationMode");
    check(f->exit_init(f->c), f, "fmi2ExitInitializationMode");
}

/* Parses exactly n comma-separated value references. */
static void vrs(const char *text, VR *out, size_t n) {
    char *end;
    for (size_t i = 0; i < n; i++) {
        out[i] = (VR)strtoul(text, &end, 10);
        if (end == text || (i + 1 < n && *end != ',') || (i + 1 == n && *end != '\0'))
            fail("bad value-reference list", text);
        text = end + 1;
    }
}

/* Section IV-A: x_d = [10 sin 0.3t, 10 cos 0.3t, 40] deg with derivatives; D = [1 + 0.5 cos 2t,
 * 1 + 0.4 sin t, 1 + cos 1.6t] N.m (as examples/closed_loop_fmpy.py and scenarios/paper-simulation.toml). */
static void command(double t, double *x) {
    const double deg = 3.14159265358979323846 / 180.0, a = 10.0 * deg, w = 0.3;
    const double s = sin(w * t), c = cos(w * t);
    const double v[9] = {a * s, a * c, 40.0 * deg, a * w * c, -a * w * s, 0.0, -a * w * w * s, -a * w * w * c, 0.0};
    memcpy(x, v, sizeof v);
}

static void wind(double t, double *d) {
    d[0] = 1.0 + 0.5 * cos(2.0 * t);
    d[1] = 1.0 + 0.4 * sin(t);
    d[2] = 1.0 + cos(1.6 * t);
}

int main(int argc, char **argv) {
    if (argc != 13) fail("usage: see the header of", "tests/master/master.c");
    const double duration = atof(argv[2]), h = atof(argv[3]);
    VR plant_out[6], plant_in[6], ctrl_in[15], ctrl_m[3];
    vrs(argv[9], plant_out, 6);
    vrs(argv[10], plant_in, 6);
    vrs(argv[11], ctrl_in, 15);
    vrs(argv[12], ctrl_m, 3);
    Callbacks cb = {logger, calloc, free, NULL, NULL};
    Fmu plant, ctrl;
    load(&plant, "QuadrotorAttitude", argv[4], argv[5], argv[8], &cb);
    load(&ctrl, "UsdeSmcController", argv[6], argv[7], argv[8], &cb);
    FILE *out = fopen(argv[1], "w");
    if (!out) fail("cannot write", argv[1]);

    const long n_steps = lround(duration / h);
    double u[15], m[3], pin[6];
    for (long n = 0; n <= n_steps; n++) {
        const double t = (double)n * h; /* computed, never accumulated */
        /* plant outputs -> controller inputs (measurement + command at t) -> controller M */
        check(plant.get_real(plant.c, plant_out, 6, u), &plant, "fmi2GetReal");
        command(t, u + 6);
        check(ctrl.set_real(ctrl.c, ctrl_in, 15, u), &ctrl, "fmi2SetReal");
        check(ctrl.get_real(ctrl.c, ctrl_m, 3, m), &ctrl, "fmi2GetReal");
        fprintf(out, "%.17g", t);
        for (int i = 0; i < 6; i++) fprintf(out, ",%.17g", u[i]);
        for (int i = 0; i < 3; i++) fprintf(out, ",%.17g", m[i]);
        fputc('\n', out);
        if (n == n_steps) break;
        /* -> plant M and D(t) -> doStep both over [t, t + h) */
        memcpy(pin, m, sizeof m);
        wind(t, pin + 3);
        check(plant.set_real(plant.c, plant_in, 6, pin), &plant, "fmi2SetReal");
        check(plant.do_step(plant.c, t, h, 1), &plant, "fmi2DoStep");
        check(ctrl.do_step(ctrl.c, t, h, 1), &ctrl, "fmi2DoStep");
    }
    fclose(out);
    plant.terminate(plant.c);
    ctrl.terminate(ctrl.c);
    plant.free_instance(plant.c);
    ctrl.free_instance(ctrl.c);
    return 0;
}

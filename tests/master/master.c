/* A minimal FMI 2.0 / FMI 3.0 Co-Simulation master in portable C: the paper's closed loop (Section IV-A)
 * of QuadrotorAttitude and UsdeSmcController in the canonical order of design.md section 3, one line of
 * outputs per communication point. Built twice by tests/python/test_win64.py, natively (gcc, loading the
 * linux64 .so files) and for Windows (x86_64-w64-mingw32-gcc, loading the win64 DLLs under wine64), so
 * that the two platforms' binaries run the very same master and their outputs can be compared; and run
 * once per FMI version, so that the FMI 2.0 and FMI 3.0 function sets of one binary can be compared too.
 *
 * usage: master VERSION OUT.csv DURATION STEP PLANT_LIB PLANT_TOKEN CTRL_LIB CTRL_TOKEN RESOURCE_URI
 *               PLANT_OUT PLANT_IN CTRL_IN CTRL_M
 * VERSION is 2 (fmi2* functions) or 3 (fmi3* functions); only the FMI calls differ, the loop is one.
 * PLANT_TOKEN, CTRL_TOKEN: the FMI 2.0 guid or the FMI 3.0 instantiationToken of modelDescription.xml.
 * RESOURCE_URI: FMI 2.0's fmuResourceLocation; FMI 3.0 passes resourcePath NULL (the FMUs read no
 * resources) and ignores it.
 * The last four are comma-separated value references (from modelDescription.xml):
 *   PLANT_OUT  phi, theta, psi, p, q, r of the plant (6)
 *   PLANT_IN   M_x, M_y, M_z, D_x, D_y, D_z of the plant (6)
 *   CTRL_IN    phi, theta, psi, p, q, r, then the command and its two derivatives (15)
 *   CTRL_M     M_x, M_y, M_z of the controller (3)
 * Each CSV line: t, the plant outputs, the controller torque M at t (17 significant digits).
 * Log messages: FMI 3.0 instantiates with loggingOn (the FMUs then trace every call, some 40,000 messages
 * per instance over 10 s), FMI 2.0 without. The master counts them, prints a warning or worse at once on
 * stderr and, at the end, one line per instance on stdout: NAME, N (messages), the first message, tab-separated. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The standard's FMI 3.0 function types, so that the compiler checks every fmi3 call against them
 * (fmi3Boolean is a 1-byte C bool, which a hand-written int would get wrong). The FMI 2.0 types below are
 * declared by hand: there every flag is an int, nothing to get wrong. */
#include "fmi3FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
#define OPEN(path) ((void *)LoadLibraryA(path))
#define SYM(lib, name) ((void *)GetProcAddress((HMODULE)(lib), name))
#else
#include <dlfcn.h>
#define OPEN(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYM(lib, name) dlsym(lib, name)
#endif

typedef unsigned int VR;
typedef int Status; /* fmi2Status and fmi3Status agree: OK = 0, Warning = 1, Discard = 2, Error = 3, Fatal = 4 */
typedef void (*Logger2)(void *, const char *, Status, const char *, const char *, ...);
typedef struct {
    Logger2 logger;
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, Status);
    void *environment;
} Callbacks2;

/* The FMI 2.0 entry points the loop uses. */
typedef struct {
    void *(*instantiate)(const char *, int, const char *, const char *, const Callbacks2 *, int, int);
    Status (*setup)(void *, int, double, double, int, double);
    Status (*enter_init)(void *);
    Status (*exit_init)(void *);
    Status (*get_real)(void *, const VR *, size_t, double *);
    Status (*set_real)(void *, const VR *, size_t, const double *);
    Status (*do_step)(void *, double, double, int);
    Status (*terminate)(void *);
    void (*free_instance)(void *);
} Fmi2;

/* The FMI 3.0 entry points the loop uses, typed by the standard's header. */
typedef struct {
    fmi3GetVersionTYPE *get_version;
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3EnterInitializationModeTYPE *enter_init;
    fmi3ExitInitializationModeTYPE *exit_init;
    fmi3GetFloat64TYPE *get_float64;
    fmi3SetFloat64TYPE *set_float64;
    fmi3DoStepTYPE *do_step;
    fmi3TerminateTYPE *terminate;
    fmi3FreeInstanceTYPE *free_instance;
} Fmi3;

typedef struct Fmu Fmu;

/* What differs between the versions: one table of these per version; the loop calls only through it. */
typedef struct {
    const char *prefix; /* "fmi2" or "fmi3", for messages */
    void (*start)(Fmu *, const char *token, const char *uri); /* load, instantiate, initialise at t = 0 */
    Status (*get)(Fmu *, const VR *, size_t, double *);
    Status (*set)(Fmu *, const VR *, size_t, const double *);
    Status (*step)(Fmu *, double t, double h);
    void (*stop)(Fmu *); /* terminate and free */
} Version;

struct Fmu {
    const Version *v;
    const char *name, *path;
    void *lib, *c;
    long n_log;           /* log messages received */
    char first_log[1024]; /* the first of them, cut to fit */
    Callbacks2 cb2;       /* FMI 2.0 callbacks, environment = this Fmu */
    union {
        Fmi2 f2;
        Fmi3 f3;
    } api;
};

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
    if (s > 1) { /* anything worse than a warning */
        fprintf(stderr, "master: %s %s of %s returned status %d\n", f->v->prefix, call, f->name, s);
        exit(1);
    }
}

/* Both versions' loggers end here: count, keep the first, show what is worse than OK. Printing every
 * call trace would write some 14 MB of stderr per run for the test to capture and throw away. */
static void received(Fmu *f, int status, const char *category, const char *message) {
    if (f->n_log++ == 0) snprintf(f->first_log, sizeof f->first_log, "%s", message);
    if (status > 0) fprintf(stderr, "[%s %d %s] %s\n", f->name, status, category, message);
}

static void open_lib(Fmu *f) {
    f->lib = OPEN(f->path);
    if (!f->lib) fail("cannot load", f->path);
}

/* ---------------------------------------------------------------- FMI 2.0 */

/* FMI 2.0 passes a printf format and its arguments; the environment is the Fmu. */
static void logger2(void *env, const char *instance, Status status, const char *category, const char *message, ...) {
    char text[1024];
    va_list args;
    (void)instance;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    received((Fmu *)env, status, category, text);
}

static void start2(Fmu *f, const char *guid, const char *uri) {
    Fmi2 *a = &f->api.f2;
    open_lib(f);
    /* A void * to function pointer conversion is what dlsym/GetProcAddress need; the casts say which. */
    a->instantiate = (void *(*)(const char *, int, const char *, const char *, const Callbacks2 *, int, int))sym(f->lib, "fmi2Instantiate");
    a->setup = (Status(*)(void *, int, double, double, int, double))sym(f->lib, "fmi2SetupExperiment");
    a->enter_init = (Status(*)(void *))sym(f->lib, "fmi2EnterInitializationMode");
    a->exit_init = (Status(*)(void *))sym(f->lib, "fmi2ExitInitializationMode");
    a->get_real = (Status(*)(void *, const VR *, size_t, double *))sym(f->lib, "fmi2GetReal");
    a->set_real = (Status(*)(void *, const VR *, size_t, const double *))sym(f->lib, "fmi2SetReal");
    a->do_step = (Status(*)(void *, double, double, int))sym(f->lib, "fmi2DoStep");
    a->terminate = (Status(*)(void *))sym(f->lib, "fmi2Terminate");
    a->free_instance = (void (*)(void *))sym(f->lib, "fmi2FreeInstance");
    f->cb2 = (Callbacks2){logger2, calloc, free, NULL, f};
    f->c = a->instantiate(f->name, 1 /* fmi2CoSimulation */, guid, uri, &f->cb2, 0, 0);
    if (!f->c) fail("fmi2Instantiate failed for", f->name);
    check(a->setup(f->c, 0, 0.0, 0.0, 0, 0.0), f, "SetupExperiment");
    check(a->enter_init(f->c), f, "EnterInitializationMode");
    check(a->exit_init(f->c), f, "ExitInitializationMode");
}

static Status get2(Fmu *f, const VR *vr, size_t n, double *x) { return f->api.f2.get_real(f->c, vr, n, x); }
static Status set2(Fmu *f, const VR *vr, size_t n, const double *x) { return f->api.f2.set_real(f->c, vr, n, x); }
static Status step2(Fmu *f, double t, double h) { return f->api.f2.do_step(f->c, t, h, 1); }

static void stop2(Fmu *f) {
    f->api.f2.terminate(f->c);
    f->api.f2.free_instance(f->c);
}

static const Version fmi2 = {"fmi2", start2, get2, set2, step2, stop2};

/* ---------------------------------------------------------------- FMI 3.0 */

/* FMI 3.0 passes the message ready-made (no printf formatting) and no instance name: the instance
 * environment is the Fmu, which knows its name. */
static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    received((Fmu *)env, (int)status, category, message);
}

static void start3(Fmu *f, const char *token, const char *uri) {
    Fmi3 *a = &f->api.f3;
    (void)uri;
    open_lib(f);
    a->get_version = (fmi3GetVersionTYPE *)sym(f->lib, "fmi3GetVersion");
    a->instantiate = (fmi3InstantiateCoSimulationTYPE *)sym(f->lib, "fmi3InstantiateCoSimulation");
    a->enter_init = (fmi3EnterInitializationModeTYPE *)sym(f->lib, "fmi3EnterInitializationMode");
    a->exit_init = (fmi3ExitInitializationModeTYPE *)sym(f->lib, "fmi3ExitInitializationMode");
    a->get_float64 = (fmi3GetFloat64TYPE *)sym(f->lib, "fmi3GetFloat64");
    a->set_float64 = (fmi3SetFloat64TYPE *)sym(f->lib, "fmi3SetFloat64");
    a->do_step = (fmi3DoStepTYPE *)sym(f->lib, "fmi3DoStep");
    a->terminate = (fmi3TerminateTYPE *)sym(f->lib, "fmi3Terminate");
    a->free_instance = (fmi3FreeInstanceTYPE *)sym(f->lib, "fmi3FreeInstance");
    /* The binary exports both function sets: make sure this one says it is the 3.0 set. */
    if (strncmp(a->get_version(), "3.", 2) != 0) fail("fmi3GetVersion does not say 3.x:", a->get_version());
    /* resourcePath NULL, loggingOn, no event mode, no early return, no intermediate update. */
    f->c = a->instantiate(f->name, token, NULL, false, true, false, false, NULL, 0, f, logger3, NULL);
    if (!f->c) fail("fmi3InstantiateCoSimulation failed for", f->name);
    check(a->enter_init(f->c, false, 0.0, 0.0, false, 0.0), f, "EnterInitializationMode");
    check(a->exit_init(f->c), f, "ExitInitializationMode");
}

static Status get3(Fmu *f, const VR *vr, size_t n, double *x) { return f->api.f3.get_float64(f->c, vr, n, x, n); }
static Status set3(Fmu *f, const VR *vr, size_t n, const double *x) { return f->api.f3.set_float64(f->c, vr, n, x, n); }

/* One step over [t, t + h): neither an event nor early return was asked for, so the FMU must reach t + h. */
static Status step3(Fmu *f, double t, double h) {
    fmi3Boolean event = false, terminate = false, early = false;
    fmi3Float64 reached = -1.0;
    Status s = f->api.f3.do_step(f->c, t, h, true, &event, &terminate, &early, &reached);
    if (s <= 1 && (event || terminate || early || reached != t + h)) {
        fprintf(stderr, "master: fmi3DoStep of %s at t = %.17g: eventHandlingNeeded %d, terminateSimulation %d, "
                        "earlyReturn %d, lastSuccessfulTime %.17g (t + h = %.17g)\n",
                f->name, t, event, terminate, early, reached, t + h);
        exit(1);
    }
    return s;
}

static void stop3(Fmu *f) {
    f->api.f3.terminate(f->c);
    f->api.f3.free_instance(f->c);
}

static const Version fmi3 = {"fmi3", start3, get3, set3, step3, stop3};

/* ---------------------------------------------------------------- the loop */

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
    if (argc != 14) fail("usage: see the header of", "tests/master/master.c");
    const Version *v = strcmp(argv[1], "2") == 0 ? &fmi2 : strcmp(argv[1], "3") == 0 ? &fmi3 : NULL;
    if (!v) fail("VERSION must be 2 or 3, not", argv[1]);
    const double duration = atof(argv[3]), h = atof(argv[4]);
    VR plant_out[6], plant_in[6], ctrl_in[15], ctrl_m[3];
    vrs(argv[10], plant_out, 6);
    vrs(argv[11], plant_in, 6);
    vrs(argv[12], ctrl_in, 15);
    vrs(argv[13], ctrl_m, 3);
    Fmu plant = {.v = v, .name = "QuadrotorAttitude", .path = argv[5]};
    Fmu ctrl = {.v = v, .name = "UsdeSmcController", .path = argv[7]};
    v->start(&plant, argv[6], argv[9]);
    v->start(&ctrl, argv[8], argv[9]);
    FILE *out = fopen(argv[2], "w");
    if (!out) fail("cannot write", argv[2]);

    const long n_steps = lround(duration / h);
    double u[15], m[3], pin[6];
    for (long n = 0; n <= n_steps; n++) {
        const double t = (double)n * h; /* computed, never accumulated */
        /* plant outputs -> controller inputs (measurement + command at t) -> controller M */
        check(v->get(&plant, plant_out, 6, u), &plant, "Get (plant outputs)");
        command(t, u + 6);
        check(v->set(&ctrl, ctrl_in, 15, u), &ctrl, "Set (controller inputs)");
        check(v->get(&ctrl, ctrl_m, 3, m), &ctrl, "Get (controller M)");
        fprintf(out, "%.17g", t);
        for (int i = 0; i < 6; i++) fprintf(out, ",%.17g", u[i]);
        for (int i = 0; i < 3; i++) fprintf(out, ",%.17g", m[i]);
        fputc('\n', out);
        if (n == n_steps) break;
        /* -> plant M and D(t) -> doStep both over [t, t + h) */
        memcpy(pin, m, sizeof m);
        wind(t, pin + 3);
        check(v->set(&plant, plant_in, 6, pin), &plant, "Set (plant inputs)");
        check(v->step(&plant, t, h), &plant, "DoStep");
        check(v->step(&ctrl, t, h), &ctrl, "DoStep");
    }
    fclose(out);
    v->stop(&plant);
    v->stop(&ctrl);
    printf("%s\t%ld\t%s\n", plant.name, plant.n_log, plant.first_log);
    printf("%s\t%ld\t%s\n", ctrl.name, ctrl.n_log, ctrl.first_log);
    return 0;
}

/* An independent C importer of the FMI 3.0 FMUs (issue 23): FMI Library 3.0.4 (FMIL, Modelon's reference
 * import library) unpacks an FMU, parses its modelDescription.xml and prints what it understood, one
 * tab-separated line per item, so that tests/python/test_fmil3.py can compare FMIL's reading with the
 * committed modelDescription/fmi3/<Name>.xml read by Python's own XML parser. Optionally it loads the binary
 * through FMIL and steps a Co-Simulation instance, for a comparison with fmpy.
 *
 * usage: check FMU UNPACK_DIR [STEPS STEP IN_VRS IN_VALUES OUT_VRS]
 *   IN_VRS, IN_VALUES, OUT_VRS: comma-separated Float64 value references and values ("-" for none);
 *   the inputs are set in Initialization Mode, then STEPS steps of STEP from t = 0 follow.
 *
 * Output lines (fields separated by tabs; "-" where the XML gives nothing):
 *   fmil     LEVEL MODULE MESSAGE     what FMIL logged at warning level or worse (expected: none)
 *   model    fmiVersion modelName instantiationToken modelIdentifier(CS)
 *   var      name vr type causality variability unit start min max   (min/max: FMIL's value; it gives the
 *            type's full range where the XML declares none)
 *   output   vr dependencies dependenciesKinds     (value references; "all" when no list is declared)
 *   initial  vr dependencies dependenciesKinds     (the InitialUnknowns, likewise)
 *   step     t out1 out2 ...                       (after each doStep; values %.17g)
 * Exit status 0 unless something failed, with the reason on stderr. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fmilib.h>

static void fail(const char *what, const char *detail) {
    fprintf(stderr, "check: %s %s\n", what, detail ? detail : "");
    exit(1);
}

/* FMIL's own diagnostics (XML problems among them) go to stdout as `fmil` lines, where the test sees them. */
static void fmil_logger(jm_callbacks *c, jm_string module, jm_log_level_enu_t level, jm_string message) {
    (void)c;
    if (level <= jm_log_level_warning) printf("fmil\t%s\t%s\t%s\n", jm_log_level_to_string(level), module, message);
}

/* The FMU's log messages (FMI 3.0: ready-made text, no instance name) go to stderr, not into the result. */
static void fmu_logger(fmi3_instance_environment_t env, fmi3_status_t status, fmi3_string_t category, fmi3_string_t message) {
    (void)env;
    fprintf(stderr, "[fmu %s %s] %s\n", fmi3_status_to_string(status), category, message);
}

static const char *or_dash(const char *s) { return s && *s ? s : "-"; }

/* start, min and max of one variable as text, by its type; "-" where the type has none. */
static void print_values(fmi3_import_variable_t *v) {
    const int has_start = fmi3_import_get_variable_has_start(v);
    const char *unit = "-";
    char start[64] = "-", min[64] = "-", max[64] = "-";
    switch (fmi3_import_get_variable_base_type(v)) {
    case fmi3_base_type_float64: {
        fmi3_import_float64_variable_t *f = fmi3_import_get_variable_as_float64(v);
        fmi3_import_unit_t *u = fmi3_import_get_float64_variable_unit(f);
        if (u) unit = fmi3_import_get_unit_name(u);
        if (has_start) snprintf(start, sizeof start, "%.17g", fmi3_import_get_float64_variable_start(f));
        snprintf(min, sizeof min, "%.17g", fmi3_import_get_float64_variable_min(f));
        snprintf(max, sizeof max, "%.17g", fmi3_import_get_float64_variable_max(f));
        break;
    }
    case fmi3_base_type_float32: {
        fmi3_import_float32_variable_t *f = fmi3_import_get_variable_as_float32(v);
        fmi3_import_unit_t *u = fmi3_import_get_float32_variable_unit(f);
        if (u) unit = fmi3_import_get_unit_name(u);
        if (has_start) snprintf(start, sizeof start, "%.9g", fmi3_import_get_float32_variable_start(f));
        snprintf(min, sizeof min, "%.9g", fmi3_import_get_float32_variable_min(f));
        snprintf(max, sizeof max, "%.9g", fmi3_import_get_float32_variable_max(f));
        break;
    }
/* The eight integer types differ only in their names: one case each, printed through long long. */
#define INTEGER(T, FMT, CAST)                                                                          \
    case fmi3_base_type_##T: {                                                                         \
        fmi3_import_##T##_variable_t *i = fmi3_import_get_variable_as_##T(v);                          \
        if (has_start) snprintf(start, sizeof start, FMT, (CAST)fmi3_import_get_##T##_variable_start(i)); \
        snprintf(min, sizeof min, FMT, (CAST)fmi3_import_get_##T##_variable_min(i));                   \
        snprintf(max, sizeof max, FMT, (CAST)fmi3_import_get_##T##_variable_max(i));                   \
        break;                                                                                         \
    }
        INTEGER(int64, "%lld", long long)
        INTEGER(int32, "%lld", long long)
        INTEGER(int16, "%lld", long long)
        INTEGER(int8, "%lld", long long)
        INTEGER(uint64, "%llu", unsigned long long)
        INTEGER(uint32, "%llu", unsigned long long)
        INTEGER(uint16, "%llu", unsigned long long)
        INTEGER(uint8, "%llu", unsigned long long)
#undef INTEGER
    case fmi3_base_type_enum: {
        fmi3_import_enum_variable_t *e = fmi3_import_get_variable_as_enum(v);
        if (has_start) snprintf(start, sizeof start, "%lld", (long long)fmi3_import_get_enum_variable_start(e));
        snprintf(min, sizeof min, "%lld", (long long)fmi3_import_get_enum_variable_min(e));
        snprintf(max, sizeof max, "%lld", (long long)fmi3_import_get_enum_variable_max(e));
        break;
    }
    case fmi3_base_type_bool:
        if (has_start)
            snprintf(start, sizeof start, "%s",
                     fmi3_import_get_boolean_variable_start(fmi3_import_get_variable_as_boolean(v)) ? "true" : "false");
        break;
    case fmi3_base_type_str:
        /* A string start may be long: printed directly rather than through the buffer. */
        printf("\t%s\t%s\t-\t-\n", unit,
               has_start ? fmi3_import_get_string_variable_start(fmi3_import_get_variable_as_string(v)) : "-");
        return;
    default: /* binary, clock: none in these FMUs; the test would see the type name */
        break;
    }
    printf("\t%s\t%s\t%s\t%s\n", unit, start, min, max);
}

/* One `output` or `initial` line: FMIL's dependency list of a model-structure entry. */
typedef int (*DependenciesOf)(fmi3_import_t *, fmi3_import_variable_t *, size_t *, int *, size_t **, char **);

static void print_structure(fmi3_import_t *fmu, const char *tag, fmi3_import_variable_list_t *list, DependenciesOf deps_of) {
    for (size_t i = 0; i < fmi3_import_get_variable_list_size(list); i++) {
        fmi3_import_variable_t *v = fmi3_import_get_variable(list, i);
        size_t n = 0, *deps = NULL;
        int all = 0;
        char *kinds = NULL;
        if (deps_of(fmu, v, &n, &all, &deps, &kinds) != 0) fail("no dependency information for", fmi3_import_get_variable_name(v));
        printf("%s\t%u\t", tag, (unsigned)fmi3_import_get_variable_vr(v));
        if (n == 0) {
            printf("%s\t%s\n", all ? "all" : "-", all ? "all" : "-");
            continue;
        }
        for (size_t k = 0; k < n; k++) printf(k ? " %zu" : "%zu", deps[k]);
        putchar('\t');
        for (size_t k = 0; k < n; k++)
            printf(k ? " %s" : "%s", fmi3_dependencies_kind_to_string((fmi3_dependencies_kind_enu_t)kinds[k]));
        putchar('\n');
    }
    fmi3_import_free_variable_list(list);
}

/* Parses a comma-separated list of value references or numbers; "-" is the empty list. */
static size_t parse_list(const char *text, double *out, size_t cap) {
    size_t n = 0;
    if (strcmp(text, "-") == 0) return 0;
    for (char *end;; text = end + 1) {
        if (n == cap) fail("list too long:", text);
        out[n++] = strtod(text, &end);
        if (end == text || (*end != ',' && *end != '\0')) fail("bad list", text);
        if (*end == '\0') return n;
    }
}

static void check_status(fmi3_status_t s, const char *call) {
    if (s != fmi3_status_ok) {
        fprintf(stderr, "check: %s returned %s\n", call, fmi3_status_to_string(s));
        exit(1);
    }
}

/* Instantiate through FMIL, set the inputs in Initialization Mode, step, print the outputs after each step. */
static void simulate(fmi3_import_t *fmu, char **argv) {
    enum { CAP = 64 };
    double in_vr[CAP], in[CAP], out_vr[CAP], out[CAP];
    const long steps = strtol(argv[0], NULL, 10);
    const double h = strtod(argv[1], NULL);
    const size_t n_in = parse_list(argv[2], in_vr, CAP), n_out = parse_list(argv[4], out_vr, CAP);
    fmi3_value_reference_t vin[CAP], vout[CAP];
    if (parse_list(argv[3], in, CAP) != n_in) fail("IN_VRS and IN_VALUES differ in length", NULL);
    for (size_t i = 0; i < n_in; i++) vin[i] = (fmi3_value_reference_t)in_vr[i];
    for (size_t i = 0; i < n_out; i++) vout[i] = (fmi3_value_reference_t)out_vr[i];

    if (fmi3_import_create_dllfmu(fmu, fmi3_fmu_kind_cs, NULL, fmu_logger) != jm_status_success)
        fail("fmi3_import_create_dllfmu failed:", fmi3_import_get_last_error(fmu));
    if (strncmp(fmi3_import_get_version(fmu), "3.", 2) != 0) fail("fmi3GetVersion does not say 3.x:", fmi3_import_get_version(fmu));
    /* resourcePath NULL: FMIL passes the unpacked resources folder. loggingOn, no event mode, no early return. */
    if (fmi3_import_instantiate_co_simulation(fmu, "fmil3", NULL, fmi3_false, fmi3_true, fmi3_false, fmi3_false, NULL, 0, NULL) != jm_status_success)
        fail("fmi3InstantiateCoSimulation failed", NULL);
    check_status(fmi3_import_enter_initialization_mode(fmu, fmi3_false, 0.0, 0.0, fmi3_false, 0.0), "fmi3EnterInitializationMode");
    check_status(fmi3_import_set_float64(fmu, vin, n_in, in, n_in), "fmi3SetFloat64");
    check_status(fmi3_import_exit_initialization_mode(fmu), "fmi3ExitInitializationMode");
    for (long n = 0; n < steps; n++) {
        const double t = (double)n * h; /* computed, never accumulated, as the other masters do */
        fmi3_boolean_t event, terminate, early;
        fmi3_float64_t reached;
        check_status(fmi3_import_do_step(fmu, t, h, fmi3_true, &event, &terminate, &early, &reached), "fmi3DoStep");
        if (event || terminate || early || reached != t + h) fail("fmi3DoStep did not complete the step", NULL);
        check_status(fmi3_import_get_float64(fmu, vout, n_out, out, n_out), "fmi3GetFloat64");
        printf("step\t%.17g", t + h);
        for (size_t i = 0; i < n_out; i++) printf("\t%.17g", out[i]);
        putchar('\n');
    }
    check_status(fmi3_import_terminate(fmu), "fmi3Terminate");
    fmi3_import_free_instance(fmu);
    fmi3_import_destroy_dllfmu(fmu);
}

int main(int argc, char **argv) {
    if (argc != 3 && argc != 8) fail("usage: see the header of", "tests/fmil3/check.c");
    jm_callbacks cb = {malloc, calloc, realloc, free, fmil_logger, jm_log_level_warning, NULL, {0}};
    fmi_import_context_t *ctx = fmi_import_allocate_context(&cb);
    if (!ctx) fail("fmi_import_allocate_context failed", NULL);
    /* FMIL unpacks the archive itself and reads the fmiVersion: no other tool touches the FMU. */
    const fmi_version_enu_t version = fmi_import_get_fmi_version(ctx, argv[1], argv[2]);
    if (version != fmi_version_3_0_enu) fail("FMIL does not read an FMI 3.0 FMU in", argv[1]);
    fmi3_import_t *fmu = fmi3_import_parse_xml(ctx, argv[2], NULL);
    if (!fmu) fail("fmi3_import_parse_xml failed for", argv[1]);

    printf("model\t%s\t%s\t%s\t%s\n", fmi3_import_get_model_standard_version(fmu), fmi3_import_get_model_name(fmu),
           fmi3_import_get_instantiation_token(fmu), or_dash(fmi3_import_get_model_identifier_CS(fmu)));
    fmi3_import_variable_list_t *vars = fmi3_import_get_variable_list(fmu, 0 /* document order */);
    for (size_t i = 0; i < fmi3_import_get_variable_list_size(vars); i++) {
        fmi3_import_variable_t *v = fmi3_import_get_variable(vars, i);
        printf("var\t%s\t%u\t%s\t%s\t%s", fmi3_import_get_variable_name(v), (unsigned)fmi3_import_get_variable_vr(v),
               fmi3_base_type_to_string(fmi3_import_get_variable_base_type(v)),
               fmi3_causality_to_string(fmi3_import_get_variable_causality(v)),
               fmi3_variability_to_string(fmi3_import_get_variable_variability(v)));
        print_values(v);
    }
    fmi3_import_free_variable_list(vars);
    print_structure(fmu, "output", fmi3_import_get_outputs_list(fmu), fmi3_import_get_output_dependencies);
    print_structure(fmu, "initial", fmi3_import_get_initial_unknowns_list(fmu), fmi3_import_get_initial_unknown_dependencies);

    if (argc == 8) simulate(fmu, argv + 3);
    fmi3_import_free(fmu);
    fmi_import_free_context(ctx);
    return 0;
}

/* A minimal FMI 2.0 co-simulation importer, the same source for Windows (run under Wine) and
 * Linux, so that the win64 DLL and the linux64 library can be given exactly the same calls.
 *
 *   fmu_driver LIBRARY RESOURCE_URI GUID INPUTS OUTPUTS
 *
 * INPUTS (text): "reals_in K vr..." / "reals_out M vr..." / "ints_out P vr..." / "steps N",
 * then N lines "t dt v1 ... vK". For each line the driver sets the K inputs, reads the M Real
 * and P Integer outputs, writes them as one line of OUTPUTS (%.17g) and calls fmi2DoStep(t, dt).
 * Then it checks, printing one "name: ok" line each (exit status 1 on any failure):
 *   state      fmi2GetFMUstate at the middle step, fmi2SetFMUstate after the run, and the second
 *              half replayed gives bit-identical outputs; the same through fmi2SerializeFMUstate
 *              and fmi2DeSerializeFMUstate into a fresh instance;
 *   instances  200 instantiate/initialize/free cycles, then 16 instances alive at once, each
 *              giving the reference outputs;
 *   bad_args   a NULL array with a non-zero count, an unknown value reference, a negative step
 *              and a NULL instance answer fmi2Error; a wrong GUID gives no instance.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_loader.h"

typedef void *Component;
typedef unsigned int Vr;
typedef int Status; /* fmi2OK 0, fmi2Warning 1, fmi2Discard 2, fmi2Error 3, fmi2Fatal 4 */
enum { FMI_OK = 0, FMI_ERROR = 3 };

typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} Callbacks;

static struct {
    Component (*instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int);
    void (*free_instance)(Component);
    Status (*setup)(Component, int, double, double, int, double);
    Status (*enter_init)(Component);
    Status (*exit_init)(Component);
    Status (*set_real)(Component, const Vr *, size_t, const double *);
    Status (*get_real)(Component, const Vr *, size_t, double *);
    Status (*get_integer)(Component, const Vr *, size_t, int *);
    Status (*do_step)(Component, double, double, int);
    Status (*get_state)(Component, void **);
    Status (*set_state)(Component, void *);
    Status (*free_state)(Component, void **);
    Status (*state_size)(Component, void *, size_t *);
    Status (*serialize)(Component, void *, char *, size_t);
    Status (*deserialize)(Component, const char *, size_t, void **);
} fmi;

static int log_count;

static void logger(void *env, const char *name, int status, const char *category, const char *fmt, ...) {
    va_list args;
    (void)env;
    log_count++;
    fprintf(stderr, "[%s %d %s] ", name ? name : "?", status, category ? category : "?");
    va_start(args, fmt);
    vfprintf(stderr, fmt, args);
    va_end(args);
    fputc('\n', stderr);
}

static const Callbacks callbacks = {logger, calloc, free, NULL, NULL};
static const char *resource_uri, *guid;
static Vr *in_vr, *real_vr, *int_vr;
static size_t n_in, n_real, n_int, n_steps;
static double *times, *dts, *inputs, *reals; /* inputs: n_steps x n_in; reals: n_steps x n_real */
static int *ints;

static void load(const char *path) {
    void *lib = load_library(path);
    *(void **)&fmi.instantiate = need(lib, "fmi2Instantiate");
    *(void **)&fmi.free_instance = need(lib, "fmi2FreeInstance");
    *(void **)&fmi.setup = need(lib, "fmi2SetupExperiment");
    *(void **)&fmi.enter_init = need(lib, "fmi2EnterInitializationMode");
    *(void **)&fmi.exit_init = need(lib, "fmi2ExitInitializationMode");
    *(void **)&fmi.set_real = need(lib, "fmi2SetReal");
    *(void **)&fmi.get_real = need(lib, "fmi2GetReal");
    *(void **)&fmi.get_integer = need(lib, "fmi2GetInteger");
    *(void **)&fmi.do_step = need(lib, "fmi2DoStep");
    *(void **)&fmi.get_state = need(lib, "fmi2GetFMUstate");
    *(void **)&fmi.set_state = need(lib, "fmi2SetFMUstate");
    *(void **)&fmi.free_state = need(lib, "fmi2FreeFMUstate");
    *(void **)&fmi.state_size = need(lib, "fmi2SerializedFMUstateSize");
    *(void **)&fmi.serialize = need(lib, "fmi2SerializeFMUstate");
    *(void **)&fmi.deserialize = need(lib, "fmi2DeSerializeFMUstate");
}

static Vr *read_vrs(FILE *f, const char *tag, size_t *n) {
    char word[32];
    if (fscanf(f, "%31s %zu", word, n) != 2 || strcmp(word, tag) != 0) {
        fprintf(stderr, "inputs: expected '%s N'\n", tag);
        exit(2);
    }
    Vr *vr = calloc(*n + 1, sizeof(Vr));
    for (size_t i = 0; i < *n; i++)
        if (fscanf(f, "%u", &vr[i]) != 1) exit(2);
    return vr;
}

static void read_inputs(const char *path) {
    FILE *f = fopen(path, "r");
    char word[32];
    if (!f) exit(2);
    in_vr = read_vrs(f, "reals_in", &n_in);
    real_vr = read_vrs(f, "reals_out", &n_real);
    int_vr = read_vrs(f, "ints_out", &n_int);
    if (fscanf(f, "%31s %zu", word, &n_steps) != 2 || strcmp(word, "steps") != 0) exit(2);
    times = calloc(n_steps, sizeof(double));
    dts = calloc(n_steps, sizeof(double));
    inputs = calloc(n_steps * n_in + 1, sizeof(double));
    reals = calloc(n_steps * n_real + 1, sizeof(double));
    ints = calloc(n_steps * n_int + 1, sizeof(int));
    for (size_t k = 0; k < n_steps; k++) {
        if (fscanf(f, "%lf %lf", &times[k], &dts[k]) != 2) exit(2);
        for (size_t i = 0; i < n_in; i++)
            if (fscanf(f, "%lf", &inputs[k * n_in + i]) != 1) exit(2);
    }
    fclose(f);
}

static Component start(const char *name) {
    Component c = fmi.instantiate(name, 1, guid, resource_uri, &callbacks, 0, 0);
    if (!c || fmi.setup(c, 0, 0.0, 0.0, 0, 0.0) != FMI_OK || fmi.enter_init(c) != FMI_OK || fmi.exit_init(c) != FMI_OK) {
        fprintf(stderr, "%s: instantiation or initialization failed\n", name);
        exit(1);
    }
    return c;
}

/* Steps from..n_steps-1; writes outputs into reals/ints, or compares with them. Returns the
 * number of differing values (comparing) or of failed calls. */
static size_t run(Component c, size_t from, int compare) {
    size_t bad = 0;
    double r[4096];
    int n[256];
    if (n_real > 4096 || n_int > 256) exit(2);
    for (size_t k = from; k < n_steps; k++) {
        bad += fmi.set_real(c, in_vr, n_in, &inputs[k * n_in]) != FMI_OK;
        bad += fmi.get_real(c, real_vr, n_real, r) != FMI_OK;
        bad += fmi.get_integer(c, int_vr, n_int, n) != FMI_OK;
        for (size_t i = 0; i < n_real; i++) {
            if (compare) bad += memcmp(&r[i], &reals[k * n_real + i], sizeof(double)) != 0;
            else reals[k * n_real + i] = r[i];
        }
        for (size_t i = 0; i < n_int; i++) {
            if (compare) bad += n[i] != ints[k * n_int + i];
            else ints[k * n_int + i] = n[i];
        }
        bad += fmi.do_step(c, times[k], dts[k], 1) != FMI_OK;
    }
    return bad;
}

static int check(const char *name, int ok) {
    printf("%s: %s\n", name, ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
}

static int state_check(void) {
    size_t middle = n_steps / 2, size = 0, bad = 0;
    void *state = NULL, *restored = NULL;
    Component c = start("state"), fresh;
    char *blob;
    for (size_t k = 0; k < middle; k++) {
        bad += fmi.set_real(c, in_vr, n_in, &inputs[k * n_in]) != FMI_OK;
        bad += fmi.do_step(c, times[k], dts[k], 1) != FMI_OK;
    }
    bad += fmi.get_state(c, &state) != FMI_OK;
    bad += run(c, middle, 1);
    bad += fmi.set_state(c, state) != FMI_OK;
    bad += run(c, middle, 1);
    bad += fmi.state_size(c, state, &size) != FMI_OK;
    blob = malloc(size + 1);
    bad += fmi.serialize(c, state, blob, size) != FMI_OK;
    fresh = start("fresh");
    bad += fmi.deserialize(fresh, blob, size, &restored) != FMI_OK;
    bad += fmi.set_state(fresh, restored) != FMI_OK;
    bad += run(fresh, middle, 1);
    fmi.free_state(c, &state);
    fmi.free_state(fresh, &restored);
    fmi.free_instance(c);
    fmi.free_instance(fresh);
    free(blob);
    return check("state", bad == 0);
}

static int instances_check(void) {
    Component alive[16];
    char name[32];
    for (int i = 0; i < 200; i++) {
        snprintf(name, sizeof name, "cycle%d", i);
        fmi.free_instance(start(name));
    }
    for (int i = 0; i < 16; i++) {
        snprintf(name, sizeof name, "alive%d", i);
        alive[i] = start(name);
    }
    size_t bad = 0;
    for (int i = 0; i < 16; i++) {
        bad += run(alive[i], 0, 1); /* each one alone gives the reference outputs */
        fmi.free_instance(alive[i]);
    }
    return check("instances", bad == 0);
}

static int bad_args_check(void) {
    Component c = start("bad");
    Vr unknown = 999999;
    double x = 0.0;
    int before = log_count, ok = 1;
    ok &= fmi.set_real(c, NULL, 1, &x) == FMI_ERROR;
    ok &= fmi.get_real(c, &unknown, 1, &x) == FMI_ERROR;
    ok &= fmi.do_step(c, 0.0, -1.0, 1) == FMI_ERROR;
    ok &= fmi.do_step(NULL, 0.0, 0.05, 1) == FMI_ERROR;
    ok &= fmi.instantiate("wrong", 1, "{not-the-guid}", resource_uri, &callbacks, 0, 0) == NULL;
    ok &= log_count > before; /* every refusal says why */
    ok &= fmi.do_step(c, 0.0, dts[0], 1) == FMI_OK; /* the instance still works */
    fmi.free_instance(c);
    return check("bad_args", ok);
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s LIBRARY RESOURCE_URI GUID INPUTS OUTPUTS\n", argv[0]);
        return 2;
    }
    load(argv[1]);
    resource_uri = argv[2];
    guid = argv[3];
    read_inputs(argv[4]);
    Component c = start("sequence");
    size_t failed_calls = run(c, 0, 0);
    fmi.free_instance(c);
    FILE *out = fopen(argv[5], "w");
    if (!out) return 2;
    for (size_t k = 0; k < n_steps; k++) {
        for (size_t i = 0; i < n_real; i++) fprintf(out, "%.17g ", reals[k * n_real + i]);
        for (size_t i = 0; i < n_int; i++) fprintf(out, "%d ", ints[k * n_int + i]);
        fputc('\n', out);
    }
    fclose(out);
    int failures = check("sequence", failed_calls == 0);
    failures += state_check();
    failures += instances_check();
    failures += bad_args_check();
    return failures ? 1 : 0;
}

/* A minimal FMI 3.0 co-simulation importer of the safety controller, the same source for
 * Windows (run under Wine) and Linux, so that the x86_64-windows DLL and the x86_64-linux
 * library can be given exactly the same calls.
 *
 *   fmu3_driver LIBRARY RESOURCE_PATH TOKEN INPUTS OUTPUTS
 *
 * RESOURCE_PATH is the extracted resources directory as a native path with a trailing
 * separator, as FMI 3.0 asks (no URI). INPUTS (text):
 *   "humans VR H"        the structural parameter; H != 1 is set in configuration mode
 *   "clock VR"           the input clock sample
 *   "float64_in K N vr..." / "float64_out ..." / "int64_out ..." / "int32_out ..." /
 *   "boolean_out ..."    K value references of arrays holding N values in all
 *   "steps S"            then S lines "t dt v1 ... vN" of the float64_in values.
 * For each line the driver sets all inputs in one fmi3SetFloat64, reads all outputs (one call
 * per type), writes them as one line of OUTPUTS and calls fmi3DoStep(t, dt).
 * Then it checks, printing one "name: ok" line each (exit status 1 on any failure), and the
 * statuses and sizes it saw, so that the two platforms' stdout can be compared whole:
 *   events     with eventModeUsed: at every step fmi3EnterEventMode, the inputs, the clock
 *              ticked by fmi3SetClock, fmi3UpdateDiscreteStates, fmi3EnterStepMode; the
 *              outputs are bit-identical to the run without event mode, and are held when
 *              the next step's inputs are set before fmi3DoStep;
 *   state      fmi3GetFMUState at the middle step, fmi3SetFMUState after the run, and the
 *              second half replayed gives bit-identical outputs; the same through
 *              fmi3SerializeFMUState and fmi3DeserializeFMUState into a fresh instance;
 *   instances  50 instantiate/initialize/free cycles, then 8 instances alive at once, each
 *              giving the reference outputs;
 *   bad_args   wrong nValues, NULL arrays, an unknown value reference, calls in the wrong
 *              state, a bad step, broken FMU states and a NULL instance answer fmi3Error,
 *              each refusal logged; a wrong token gives no instance.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_loader.h"

typedef void *Instance;
typedef void *State;
typedef uint32_t Vr;
typedef int Status; /* fmi3OK 0, fmi3Warning 1, fmi3Discard 2, fmi3Error 3, fmi3Fatal 4 */
enum { FMI_OK = 0, FMI_ERROR = 3 };

typedef void (*LogMessage)(void *, Status, const char *, const char *);
typedef void (*IntermediateUpdate)(void *, double, bool, bool, bool, bool, bool *, double *);

static struct {
    Instance (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool,
                            const Vr *, size_t, void *, LogMessage, IntermediateUpdate);
    void (*free_instance)(Instance);
    Status (*enter_config)(Instance);
    Status (*exit_config)(Instance);
    Status (*enter_init)(Instance, bool, double, double, bool, double);
    Status (*exit_init)(Instance);
    Status (*enter_event)(Instance);
    Status (*enter_step)(Instance);
    Status (*update_discrete)(Instance, bool *, bool *, bool *, bool *, bool *, double *);
    Status (*terminate)(Instance);
    Status (*set_uint64)(Instance, const Vr *, size_t, const uint64_t *, size_t);
    Status (*set_float64)(Instance, const Vr *, size_t, const double *, size_t);
    Status (*get_float64)(Instance, const Vr *, size_t, double *, size_t);
    Status (*get_int64)(Instance, const Vr *, size_t, int64_t *, size_t);
    Status (*get_int32)(Instance, const Vr *, size_t, int32_t *, size_t);
    Status (*get_boolean)(Instance, const Vr *, size_t, bool *, size_t);
    Status (*set_clock)(Instance, const Vr *, size_t, const bool *);
    Status (*get_interval)(Instance, const Vr *, size_t, double *, int *);
    Status (*do_step)(Instance, double, double, bool, bool *, bool *, bool *, double *);
    Status (*get_state)(Instance, State *);
    Status (*set_state)(Instance, State);
    Status (*free_state)(Instance, State *);
    Status (*state_size)(Instance, State, size_t *);
    Status (*serialize)(Instance, State, uint8_t *, size_t);
    Status (*deserialize)(Instance, const uint8_t *, size_t, State *);
} fmi;

/* The value references of some arrays and how many values they hold together. */
typedef struct {
    size_t n_vr, n;
    Vr *vr;
} Group;

static int log_count;

static void logger(void *env, Status status, const char *category, const char *message) {
    (void)env;
    log_count++;
    fprintf(stderr, "[%d %s] %s\n", status, category ? category : "?", message ? message : "?");
}

static const char *resource_path, *token;
static Vr humans_vr, clock_vr;
static uint64_t humans;
static Group in, f64_out, i64_out, i32_out, bool_out;
static size_t n_steps;
/* Per step: inputs (n_steps x in.n) and the outputs of the run without event mode. */
static double *times, *dts, *inputs, *f64_ref;
static int64_t *i64_ref;
static int32_t *i32_ref;
static bool *bool_ref;

static void load(const char *path) {
    void *lib = load_library(path);
    *(void **)&fmi.instantiate = need(lib, "fmi3InstantiateCoSimulation");
    *(void **)&fmi.free_instance = need(lib, "fmi3FreeInstance");
    *(void **)&fmi.enter_config = need(lib, "fmi3EnterConfigurationMode");
    *(void **)&fmi.exit_config = need(lib, "fmi3ExitConfigurationMode");
    *(void **)&fmi.enter_init = need(lib, "fmi3EnterInitializationMode");
    *(void **)&fmi.exit_init = need(lib, "fmi3ExitInitializationMode");
    *(void **)&fmi.enter_event = need(lib, "fmi3EnterEventMode");
    *(void **)&fmi.enter_step = need(lib, "fmi3EnterStepMode");
    *(void **)&fmi.update_discrete = need(lib, "fmi3UpdateDiscreteStates");
    *(void **)&fmi.terminate = need(lib, "fmi3Terminate");
    *(void **)&fmi.set_uint64 = need(lib, "fmi3SetUInt64");
    *(void **)&fmi.set_float64 = need(lib, "fmi3SetFloat64");
    *(void **)&fmi.get_float64 = need(lib, "fmi3GetFloat64");
    *(void **)&fmi.get_int64 = need(lib, "fmi3GetInt64");
    *(void **)&fmi.get_int32 = need(lib, "fmi3GetInt32");
    *(void **)&fmi.get_boolean = need(lib, "fmi3GetBoolean");
    *(void **)&fmi.set_clock = need(lib, "fmi3SetClock");
    *(void **)&fmi.get_interval = need(lib, "fmi3GetIntervalDecimal");
    *(void **)&fmi.do_step = need(lib, "fmi3DoStep");
    *(void **)&fmi.get_state = need(lib, "fmi3GetFMUState");
    *(void **)&fmi.set_state = need(lib, "fmi3SetFMUState");
    *(void **)&fmi.free_state = need(lib, "fmi3FreeFMUState");
    *(void **)&fmi.state_size = need(lib, "fmi3SerializedFMUStateSize");
    *(void **)&fmi.serialize = need(lib, "fmi3SerializeFMUState");
    *(void **)&fmi.deserialize = need(lib, "fmi3DeserializeFMUState");
}

static void expect_tag(FILE *f, const char *tag) {
    char word[32];
    if (fscanf(f, "%31s", word) != 1 || strcmp(word, tag) != 0) {
        fprintf(stderr, "inputs: expected '%s'\n", tag);
        exit(2);
    }
}

static Group read_group(FILE *f, const char *tag) {
    Group g;
    expect_tag(f, tag);
    if (fscanf(f, "%zu %zu", &g.n_vr, &g.n) != 2) exit(2);
    g.vr = calloc(g.n_vr + 1, sizeof(Vr));
    for (size_t i = 0; i < g.n_vr; i++)
        if (fscanf(f, "%u", &g.vr[i]) != 1) exit(2);
    return g;
}

static void read_inputs(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) exit(2);
    expect_tag(f, "humans");
    if (fscanf(f, "%u %llu", &humans_vr, (unsigned long long *)&humans) != 2) exit(2);
    expect_tag(f, "clock");
    if (fscanf(f, "%u", &clock_vr) != 1) exit(2);
    in = read_group(f, "float64_in");
    f64_out = read_group(f, "float64_out");
    i64_out = read_group(f, "int64_out");
    i32_out = read_group(f, "int32_out");
    bool_out = read_group(f, "boolean_out");
    expect_tag(f, "steps");
    if (fscanf(f, "%zu", &n_steps) != 1) exit(2);
    times = calloc(n_steps, sizeof(double));
    dts = calloc(n_steps, sizeof(double));
    inputs = calloc(n_steps * in.n + 1, sizeof(double));
    f64_ref = calloc(n_steps * f64_out.n + 1, sizeof(double));
    i64_ref = calloc(n_steps * i64_out.n + 1, sizeof(int64_t));
    i32_ref = calloc(n_steps * i32_out.n + 1, sizeof(int32_t));
    bool_ref = calloc(n_steps * bool_out.n + 1, sizeof(bool));
    for (size_t k = 0; k < n_steps; k++) {
        if (fscanf(f, "%lf %lf", &times[k], &dts[k]) != 2) exit(2);
        for (size_t i = 0; i < in.n; i++)
            if (fscanf(f, "%lf", &inputs[k * in.n + i]) != 1) exit(2);
    }
    fclose(f);
}

static Instance instantiate(const char *name, const char *with_token, bool event_mode) {
    return fmi.instantiate(name, with_token, resource_path, false, true, event_mode, false, NULL, 0,
                           NULL, logger, NULL);
}

/* Configured, initialized and in Step Mode (with event mode: still in the Event Mode that
 * initialization ends in, so that the first step's tick comes before any fmi3DoStep). */
static Instance start(const char *name, bool event_mode) {
    Instance c = instantiate(name, token, event_mode);
    size_t bad = c == NULL;
    if (c && humans != 1) {
        bad += fmi.enter_config(c) != FMI_OK;
        bad += fmi.set_uint64(c, &humans_vr, 1, &humans, 1) != FMI_OK;
        bad += fmi.exit_config(c) != FMI_OK;
    }
    if (c) {
        bad += fmi.enter_init(c, false, 0.0, times[0], false, 0.0) != FMI_OK;
        bad += fmi.exit_init(c) != FMI_OK;
    }
    if (bad) {
        fprintf(stderr, "%s: instantiation, configuration or initialization failed\n", name);
        exit(1);
    }
    return c;
}

static size_t step(Instance c, size_t k) {
    bool event = false, terminate = false, early = false;
    double last = 0.0;
    size_t bad = fmi.do_step(c, times[k], dts[k], true, &event, &terminate, &early, &last) != FMI_OK;
    return bad + terminate + early;
}

/* The outputs now against (compare) or into (record) those of step k of the reference run:
 * the number of failed calls plus, comparing, of values that differ in any bit. */
static size_t outputs(Instance c, size_t k, int compare) {
    static double f[4096];
    static int64_t i64[256];
    static int32_t i32[256];
    static bool b[256];
    size_t bad = 0;
    if (f64_out.n > 4096 || i64_out.n > 256 || i32_out.n > 256 || bool_out.n > 256) exit(2);
    bad += fmi.get_float64(c, f64_out.vr, f64_out.n_vr, f, f64_out.n) != FMI_OK;
    bad += fmi.get_int64(c, i64_out.vr, i64_out.n_vr, i64, i64_out.n) != FMI_OK;
    bad += fmi.get_int32(c, i32_out.vr, i32_out.n_vr, i32, i32_out.n) != FMI_OK;
    bad += fmi.get_boolean(c, bool_out.vr, bool_out.n_vr, b, bool_out.n) != FMI_OK;
    if (!compare) {
        memcpy(&f64_ref[k * f64_out.n], f, f64_out.n * sizeof(double));
        memcpy(&i64_ref[k * i64_out.n], i64, i64_out.n * sizeof(int64_t));
        memcpy(&i32_ref[k * i32_out.n], i32, i32_out.n * sizeof(int32_t));
        memcpy(&bool_ref[k * bool_out.n], b, bool_out.n * sizeof(bool));
        return bad;
    }
    for (size_t i = 0; i < f64_out.n; i++) bad += memcmp(&f[i], &f64_ref[k * f64_out.n + i], sizeof(double)) != 0;
    for (size_t i = 0; i < i64_out.n; i++) bad += i64[i] != i64_ref[k * i64_out.n + i];
    for (size_t i = 0; i < i32_out.n; i++) bad += i32[i] != i32_ref[k * i32_out.n + i];
    for (size_t i = 0; i < bool_out.n; i++) bad += b[i] != bool_ref[k * bool_out.n + i];
    return bad;
}

static size_t set_inputs(Instance c, size_t k) {
    return fmi.set_float64(c, in.vr, in.n_vr, &inputs[k * in.n], in.n) != FMI_OK;
}

/* Steps from..n_steps-1 without event mode, recording or comparing the outputs. */
static size_t run(Instance c, size_t from, int compare) {
    size_t bad = 0;
    for (size_t k = from; k < n_steps; k++) {
        bad += set_inputs(c, k);
        bad += outputs(c, k, compare);
        bad += step(c, k);
    }
    return bad;
}

static int check(const char *name, int ok) {
    printf("%s: %s\n", name, ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
}

static void write_outputs(const char *path) {
    FILE *out = fopen(path, "w");
    if (!out) exit(2);
    for (size_t k = 0; k < n_steps; k++) {
        for (size_t i = 0; i < f64_out.n; i++) fprintf(out, "%.17g ", f64_ref[k * f64_out.n + i]);
        for (size_t i = 0; i < i64_out.n; i++) fprintf(out, "%lld ", (long long)i64_ref[k * i64_out.n + i]);
        for (size_t i = 0; i < i32_out.n; i++) fprintf(out, "%d ", (int)i32_ref[k * i32_out.n + i]);
        for (size_t i = 0; i < bool_out.n; i++) fprintf(out, "%d ", (int)bool_ref[k * bool_out.n + i]);
        fputc('\n', out);
    }
    fclose(out);
}

static int events_check(void) {
    Instance c = start("events", true);
    bool tick = true, flags[5];
    double interval = 0.0, next_time = 0.0;
    int qualifier = -1;
    size_t bad = fmi.get_interval(c, &clock_vr, 1, &interval, &qualifier) != FMI_OK;
    printf("interval: %.17g qualifier %d\n", interval, qualifier);
    for (size_t k = 0; k < n_steps; k++) {
        if (k > 0) bad += fmi.enter_event(c) != FMI_OK;
        bad += set_inputs(c, k);
        bad += fmi.set_clock(c, &clock_vr, 1, &tick) != FMI_OK;
        bad += fmi.update_discrete(c, &flags[0], &flags[1], &flags[2], &flags[3], &flags[4], &next_time) != FMI_OK;
        bad += flags[0] || flags[1]; /* no further event iteration, no termination */
        bad += fmi.enter_step(c) != FMI_OK;
        bad += outputs(c, k, 1);
        if (k + 1 < n_steps) { /* between ticks the outputs stay those of the tick */
            bad += set_inputs(c, k + 1);
            bad += outputs(c, k, 1);
            bad += set_inputs(c, k);
        }
        bad += step(c, k);
    }
    bad += fmi.terminate(c) != FMI_OK;
    fmi.free_instance(c);
    return check("events", bad == 0);
}

static int state_check(void) {
    size_t middle = n_steps / 2, size = 0, bad = 0;
    State state = NULL, restored = NULL;
    Instance c = start("state", false), fresh;
    uint8_t *blob;
    for (size_t k = 0; k < middle; k++) {
        bad += set_inputs(c, k);
        bad += step(c, k);
    }
    bad += fmi.get_state(c, &state) != FMI_OK;
    bad += run(c, middle, 1);
    bad += fmi.set_state(c, state) != FMI_OK;
    bad += run(c, middle, 1);
    bad += fmi.state_size(c, state, &size) != FMI_OK;
    printf("state size: %zu\n", size);
    blob = malloc(size + 1);
    bad += fmi.serialize(c, state, blob, size) != FMI_OK;
    fresh = start("fresh", false);
    bad += fmi.deserialize(fresh, blob, size, &restored) != FMI_OK;
    bad += fmi.set_state(fresh, restored) != FMI_OK;
    bad += run(fresh, middle, 1);
    bad += fmi.free_state(c, &state) != FMI_OK;
    bad += fmi.free_state(fresh, &restored) != FMI_OK;
    bad += state != NULL || restored != NULL; /* freeing sets the caller's pointer to NULL */
    fmi.free_instance(c);
    fmi.free_instance(fresh);
    free(blob);
    return check("state", bad == 0);
}

static int instances_check(void) {
    Instance alive[8];
    char name[32];
    size_t bad = 0;
    for (int i = 0; i < 50; i++) {
        snprintf(name, sizeof name, "cycle%d", i);
        fmi.free_instance(start(name, i % 2 == 1));
    }
    for (int i = 0; i < 8; i++) {
        snprintf(name, sizeof name, "alive%d", i);
        alive[i] = start(name, false);
    }
    for (int i = 0; i < 8; i++) {
        bad += run(alive[i], 0, 1); /* each one alone gives the reference outputs */
        fmi.free_instance(alive[i]);
    }
    return check("instances", bad == 0);
}

static int bad_args_check(void) {
    Instance c = start("bad", false);
    Vr unknown = 999999;
    double x[4096] = {0.0}, last = 0.0;
    bool flag = false, tick = true;
    uint64_t two = 2;
    State state = NULL, stale, broken = NULL;
    size_t size = 0;
    uint8_t *blob;
    Status s[20];
    int n = 0, before = log_count, ok = 1;
    if (in.n + 1 > 4096 || f64_out.n + 1 > 4096) exit(2);
    /* a value count that is not the arrays' */
    s[n++] = fmi.set_float64(c, in.vr, in.n_vr, &inputs[0], in.n - 1);
    s[n++] = fmi.get_float64(c, f64_out.vr, f64_out.n_vr, x, f64_out.n + 1);
    s[n++] = fmi.get_int64(c, i64_out.vr, i64_out.n_vr, (int64_t *)x, i64_out.n + 1);
    /* NULL arrays with non-zero counts, an unknown value reference */
    s[n++] = fmi.set_float64(c, in.vr, in.n_vr, NULL, in.n);
    s[n++] = fmi.get_float64(c, NULL, 1, x, 1);
    s[n++] = fmi.get_float64(c, &unknown, 1, x, 1);
    /* calls the state machine does not allow in Step Mode (without event mode) */
    s[n++] = fmi.set_uint64(c, &humans_vr, 1, &two, 1);
    s[n++] = fmi.enter_config(c);
    s[n++] = fmi.enter_event(c);
    s[n++] = fmi.enter_step(c);
    s[n++] = fmi.set_clock(c, &clock_vr, 1, &tick);
    s[n++] = fmi.exit_init(c);
    /* a step of negative length, at a time that is not the instance's */
    s[n++] = fmi.do_step(c, 0.0, -dts[0], true, &flag, &flag, &flag, &last);
    s[n++] = fmi.do_step(c, times[0] + 1.0, dts[0], true, &flag, &flag, &flag, &last);
    /* a NULL state, a serialized state cut short, a freed state */
    ok &= fmi.get_state(c, &state) == FMI_OK && fmi.state_size(c, state, &size) == FMI_OK;
    blob = malloc(size + 1);
    ok &= fmi.serialize(c, state, blob, size) == FMI_OK;
    s[n++] = fmi.set_state(c, NULL);
    s[n++] = fmi.deserialize(c, blob, size / 2, &broken);
    stale = state;
    ok &= fmi.free_state(c, &state) == FMI_OK;
    s[n++] = fmi.state_size(c, stale, &size);
    /* a NULL instance */
    s[n++] = fmi.do_step(NULL, 0.0, dts[0], true, &flag, &flag, &flag, &last);
    free(blob);
    printf("bad_args statuses:");
    for (int i = 0; i < n; i++) {
        printf(" %d", s[i]);
        ok &= s[i] == FMI_ERROR;
    }
    printf("\n");
    ok &= instantiate("wrong", "{00000000-0000-0000-0000-000000000000}", false) == NULL;
    ok &= log_count - before >= n; /* every refusal but the NULL instance's says why, and the token's */
    ok &= step(c, 0) == 0; /* the instance still works */
    fmi.free_instance(c);
    return check("bad_args", ok);
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s LIBRARY RESOURCE_PATH TOKEN INPUTS OUTPUTS\n", argv[0]);
        return 2;
    }
    load(argv[1]);
    resource_path = argv[2];
    token = argv[3];
    read_inputs(argv[4]);
    Instance c = start("sequence", false);
    size_t failed_calls = run(c, 0, 0);
    failed_calls += fmi.terminate(c) != FMI_OK;
    fmi.free_instance(c);
    write_outputs(argv[5]);
    int failures = check("sequence", failed_calls == 0);
    failures += events_check();
    failures += state_check();
    failures += instances_check();
    failures += bad_args_check();
    return failures ? 1 : 0;
}

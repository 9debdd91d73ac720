/* Loading an FMU's shared library by the same code on Windows (LoadLibrary/GetProcAddress,
 * run under Wine) and on Linux (dlopen/dlsym), so that the importers in this directory make
 * exactly the same calls on both platforms. A missing library or symbol exits with status 2,
 * which the tests tell apart from a failed check (status 1). */
#ifndef FMU_LOADER_H
#define FMU_LOADER_H

#include <stdio.h>
#include <stdlib.h>

#ifdef _WIN32
#include <windows.h>
#define LOAD(path) ((void *)LoadLibraryA(path))
#define SYM(lib, name) ((void *)GetProcAddress((HMODULE)(lib), name))
#else
#include <dlfcn.h>
#define LOAD(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYM(lib, name) dlsym(lib, name)
#endif

static void *load_library(const char *path) {
    void *lib = LOAD(path);
    if (!lib) {
        fprintf(stderr, "cannot load %s\n", path);
        exit(2);
    }
    return lib;
}

static void *need(void *lib, const char *name) {
    void *f = SYM(lib, name);
    if (!f) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(2);
    }
    return f;
}

#endif

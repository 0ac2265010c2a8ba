/* The fmi2CallbackLogger of the conformance suite (fmi2_conformance::LogRecorder).
 *
 * An FMI 2.0 logger is variadic, and stable Rust cannot define a variadic function, hence
 * this file. It hands every call to a Rust sink, with the message as the FMU passed it and
 * as a printf-formatting importer would show it. The message is formatted only when every
 * '%' in it is doubled, the only form an FMU may send without variadic arguments: anything
 * else (a bare "%s") would make vsnprintf read arguments that were never passed. */

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_conformance_sink)(void *context, void *environment,
                                      const char *instance_name, unsigned int status,
                                      const char *category, const char *message,
                                      const char *formatted);

/* What the suite passes as componentEnvironment. */
struct fmi2_conformance_environment {
    fmi2_conformance_sink sink;
    void *context;
};

static int only_doubled_percents(const char *message) {
    for (; *message != '\0'; message++) {
        if (*message == '%') {
            if (message[1] != '%') {
                return 0;
            }
            message++;
        }
    }
    return 1;
}

void conformance_logger_for_fmi2(void *environment, const char *instance_name,
                             unsigned int status, const char *category,
                             const char *message, ...) {
    struct fmi2_conformance_environment *env = environment;
    char *formatted = NULL;
    if (env == NULL || env->sink == NULL) {
        return; /* the FMU did not pass componentEnvironment back: the suite sees no message */
    }
    if (message != NULL && only_doubled_percents(message)) {
        va_list args;
        int length;
        va_start(args, message);
        length = vsnprintf(NULL, 0, message, args);
        va_end(args);
        if (length >= 0) {
            formatted = malloc((size_t)length + 1);
            if (formatted != NULL) {
                va_start(args, message);
                vsnprintf(formatted, (size_t)length + 1, message, args);
                va_end(args);
            }
        }
    }
    env->sink(env->context, environment, instance_name, status, category, message, formatted);
    free(formatted);
}

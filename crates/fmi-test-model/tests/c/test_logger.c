/* A C logger for the integration tests: formats the printf-style message of
 * fmi2CallbackLogger and hands it, with the raw format string, to a Rust sink. */

#include <stdarg.h>
#include <stdio.h>

typedef void (*uam_test_sink)(void *context, const char *instance_name, int status,
                              const char *category, const char *format, const char *message);

/* The componentEnvironment the tests pass to fmi2Instantiate. */
typedef struct {
    uam_test_sink sink;
    void *context;
} uam_test_environment;

void uam_test_logger(void *environment, const char *instance_name, int status,
                     const char *category, const char *format, ...) {
    char message[8192];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    const uam_test_environment *env = (const uam_test_environment *)environment;
    if (env != NULL && env->sink != NULL) {
        env->sink(env->context, instance_name, status, category, format, message);
    }
}

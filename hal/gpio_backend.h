// Shared between hal/gpio*.c only: what a GPIO backend provides to the common layer in hal/gpio.c,
// which owns the line table, the logical/physical mapping and the debounce. Levels here are physical.
#ifndef HAL_GPIO_BACKEND_H
#define HAL_GPIO_BACKEND_H

#include <stdbool.h> // bool
#include <stddef.h>  // size_t
#include <stdint.h>  // uint64_t

// Called by a backend's drain for each input event: the line at offset is now at physical level.
typedef void (*gpio_edge_fn)(unsigned offset, bool level);

typedef struct gpio_backend {
    const char *prefix;                                              // "sim:", "chip:"
    int (*open)(const char *arg, char *err, size_t err_size);        // 0 / -errno
    // Requests line idx (0..GPIO_LINES_MAX-1) as input; *level gets its physical level now.
    int (*in_request)(int idx, unsigned offset, bool *level, char *err, size_t err_size);
    // Requests line idx as output at physical level `level` (`logical` is the same level seen by the app).
    int (*out_request)(int idx, unsigned offset, bool level, bool logical, const char *name, char *err,
                       size_t err_size);
    int (*write)(int idx, bool level, bool logical, const char *name); // 0 / -errno; async-signal-safe if possible
    int (*event_fd)(void);                                           // -1 if none
    int (*drain)(gpio_edge_fn edge);                                 // 0 / -errno, never blocks
    void (*close)(void);
} gpio_backend;

extern const gpio_backend gpio_backend_sim;
extern const gpio_backend gpio_backend_gpiod;

#endif

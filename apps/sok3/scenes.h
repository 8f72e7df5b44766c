/* The demo scenes compiled into the sok3 command, the paper application, the tests and the
 * benchmarks (scenes/NAME.toml, generated/NAME/). Not part of libsok3: an application uses the
 * descriptor of its own scene (sok3_<name>, from sok3_add_scene) directly. */
#ifndef SOK3_APPS_SCENES_H
#define SOK3_APPS_SCENES_H

#include <stddef.h>

#include "sok3/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The compiled-in scenes (double descriptors), in the order of apps/sok3/CMakeLists.txt. */
extern const sok3_model *const sok3_scenes[];
extern const size_t sok3_nscenes;

/* The compiled-in scene called name, or NULL (also for a NULL name). */
const sok3_model *sok3_scene_find(const char *name);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_APPS_SCENES_H */

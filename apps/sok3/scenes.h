/* The demo scenes compiled into the sok3 command, the paper application, the tests and the
 * benchmarks (scenes/NAME.toml; their models in generated/MODEL/). Not part of libsok3: an
 * application uses the descriptors of its own scenes (sok3_scene_<name>, sok3_<model>_system,
 * from sok3_add_scene) directly. */
#ifndef SOK3_APPS_SCENES_H
#define SOK3_APPS_SCENES_H

#include <stddef.h>

#include "sok3/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The compiled-in scenes (double descriptors), in the order of SOK3_SCENES (CMakeLists.txt). */
extern const sok3_scene *const sok3_scenes[];
extern const size_t sok3_nscenes;

/* The compiled-in scene called name, or NULL (also for a NULL name). */
const sok3_scene *sok3_scene_find(const char *name);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_APPS_SCENES_H */

/* Preloaded (LD_PRELOAD) into the render and cli tests of the sanitizer stage only:
 * dlclose() does nothing, so every shared library stays loaded until the process exits.
 * The Vulkan loader unloads the driver and the layers in vkDestroyInstance; what they
 * kept allocated is then reported by LeakSanitizer at exit from an "<unknown module>",
 * which no suppression can name. Kept loaded, each such leak is attributed to its
 * library and lsan.supp can suppress exactly those libraries. */
#include <stddef.h>

int dlclose(void *handle) {
  (void)handle;
  return 0;
}

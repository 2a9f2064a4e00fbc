/* Sanitizer builds only (cmake/Sanitizers.cmake links this into every executable).
 *
 * Mesa's EGL dlcloses its DRI driver (dri/swrast_dri.so, llvmpipe) at the last eglTerminate.
 * The driver's static data still points at heap blocks it allocated during draws, and once it
 * is unmapped LeakSanitizer finds those blocks unreferenced and reports them as leaks of an
 * "<unknown module>", which no suppression can name. Open MPI does the same with its MCA
 * components (openmpi3/mca_*.so) at MPI_Finalize. libglvnd's libEGL.so.1 does the same with its
 * vendor library libEGL_mesa.so.0 at its teardown: Mesa's list of displays (a 1608-byte record per
 * eglGetPlatformDisplay, kept for the process's life by design) lives in that library's static
 * data. Keeping those three kinds of library mapped (this dlclose skips only handles whose file
 * lies in a "/dri/" or "/openmpi3/" folder or is named libEGL_mesa) keeps that memory reachable,
 * or at least reported under the library's name (.ci/lsan.supp); every other dlclose (the policy
 * plug-ins, for one) is the real one. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <link.h>
#include <string.h>

int dlclose(void* handle) {
  static int (*next)(void*) = NULL;
  struct link_map* map = NULL;
  if (handle != NULL && dlinfo(handle, RTLD_DI_LINKMAP, &map) == 0 && map != NULL &&
      map->l_name != NULL &&
      (strstr(map->l_name, "/dri/") != NULL || strstr(map->l_name, "/openmpi3/") != NULL ||
       strstr(map->l_name, "/libEGL_mesa.so") != NULL))
    return 0;
  if (next == NULL) next = (int (*)(void*))dlsym(RTLD_NEXT, "dlclose");
  return next(handle);
}

// Declarations LAMMPS' plugin loader expects; the wheel ships no lammpsplugin.h, so they are
// stated here (C layout of the registration record, LAMMPS 22 Jul 2025).
#ifndef LMPDEM_PLUGIN_H
#define LMPDEM_PLUGIN_H

#ifndef LMPDEM_LAMMPS_WHEEL
#define LMPDEM_LAMMPS_WHEEL "unknown"
#endif
#define LMPDEM_LAMMPS_NUM_VER 20250722

extern "C" {
typedef void *(lammpsplugin_factory1)(void *);
typedef void *(lammpsplugin_factory2)(void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif

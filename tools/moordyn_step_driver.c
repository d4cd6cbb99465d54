/* Runs a MoorDyn v2 deck through MoorDyn-C's API as the reference runs of MoorDyn's test decks
   were made (docs/verification.md, "MoorDyn's test decks"): coupled points held at their deck
   positions, the API stepped to each output time t_j = j DT_OUT (dt = t_j - t), or with
   --every by DT_OUT each call (dt = DT_OUT). MoorDyn writes its own output files beside the
   deck. Not part of the build; against a MoorDyn-C build:

     cc -O2 -o moordyn_step_driver tools/moordyn_step_driver.c -I$MD/source -I$MD/build/source \
        -L$MD/build/source -lmoordyn -Wl,-rpath,$MD/build/source -lm

   usage: moordyn_step_driver DECK T_END DT_OUT [--every] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "MoorDyn2.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: %s DECK T_END DT_OUT [--every]\n", argv[0]);
    return 2;
  }
  const double t_end = atof(argv[2]), dt_out = atof(argv[3]);
  const int every = argc > 4 && strcmp(argv[4], "--every") == 0;
  MoorDyn md = MoorDyn_Create(argv[1]);
  if (!md) return 1;
  unsigned int n_dof = 0, n_points = 0, k = 0;
  MoorDyn_NCoupledDOF(md, &n_dof);
  double* x = calloc(n_dof + 1, sizeof(double));
  double* xd = calloc(n_dof + 1, sizeof(double));
  double* f = calloc(n_dof + 1, sizeof(double));
  MoorDyn_GetNumberPoints(md, &n_points);
  for (unsigned int i = 1; i <= n_points; i++) {  // coupled points where the deck puts them
    MoorDynPoint p = MoorDyn_GetPoint(md, i);
    int type = 0;
    MoorDyn_GetPointType(p, &type);
    if (type == -1 && k + 3 <= n_dof) {
      MoorDyn_GetPointPos(p, x + k);
      k += 3;
    }
  }
  if (k != n_dof) {
    fprintf(stderr, "%u coupled degrees of freedom, coupled points give %u\n", n_dof, k);
    return 1;
  }
  if (MoorDyn_Init(md, x, xd) != MOORDYN_SUCCESS) return 1;
  double t = 0;
  const long n_out = (long)(t_end / dt_out + 0.5);
  for (long j = 0; j < n_out; j++) {
    double dt = every ? dt_out : (double)(j + 1) * dt_out - t;
    if (MoorDyn_Step(md, x, xd, f, &t, &dt) != MOORDYN_SUCCESS) {
      fprintf(stderr, "MoorDyn_Step failed at t = %g s\n", t);
      return 3;
    }
  }
  MoorDyn_Close(md);
  free(x);
  free(xd);
  free(f);
  return 0;
}

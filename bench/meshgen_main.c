/* meshgen_main.c: writes a structured test mesh (.inp) -- used by bench/ scripts.
 * usage: meshgen TYPE SHAPE(brick|annulus|bracket) n0 n1 n2 a b c E nu rho > mesh.inp
 *        meshgen disc_pad [TYPE [nr nt nz pr pt pl pb]] > disc_pad.inp   (the disc-pad CEA
 *        benchmark of data/meshes: C3D8I, cells 4 64 2 3 8 2 1 by default) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tests/meshgen.h"

int main(int argc, char **argv)
{
    mg_spec s;
    if ((argc == 2 || argc == 3 || argc == 10) && !strcmp(argv[1], "disc_pad")) { /* the CEA benchmark */
        mg_disc_pad d = {0.07, 0.14, 0.012, 0.095, 0.135, 50, 0.010, 0.005, 4, 64, 2, 3, 8, 2, 1, NULL};
        if (argc >= 3) d.type = argv[2];
        if (argc == 10) {
            int *cells[7] = {&d.nr, &d.nt, &d.nz, &d.pr, &d.pt, &d.pl, &d.pb}, i;
            for (i = 0; i < 7; i++)
                if ((*cells[i] = atoi(argv[3 + i])) < 1) {
                    fprintf(stderr, "meshgen disc_pad: cell count %d is '%s' (must be >= 1)\n", i + 1, argv[3 + i]);
                    return 1;
                }
        }
        return mg_write_disc_pad(stdout, &d) > 0 ? 0 : 1;
    }
    if (argc != 12) {
        fprintf(stderr, "usage: meshgen TYPE brick|annulus|bracket n0 n1 n2 a b c E nu rho\n");
        return 1;
    }
    memset(&s, 0, sizeof s);
    s.type = argv[1];
    s.shape = !strcmp(argv[2], "annulus") ? 1 : !strcmp(argv[2], "bracket") ? 2 : 0;
    s.n[0] = atoi(argv[3]);
    s.n[1] = atoi(argv[4]);
    s.n[2] = atoi(argv[5]);
    s.a = atof(argv[6]);
    s.b = atof(argv[7]);
    s.c = atof(argv[8]);
    s.E = atof(argv[9]);
    s.nu = atof(argv[10]);
    s.rho = atof(argv[11]);
    return mg_write(stdout, &s) > 0 ? 0 : 1;
}

/* fe_study.h: the FE study config shared by `squeal modes` and `squeal condense`. */
#ifndef FE_STUDY_H
#define FE_STUDY_H
#include "fe.h"

#define FE_MAX_STUDY_BC 1000

typedef struct fe_study_bc {
    char *nset;
    double dofs[2];
    int ndofs;
    double value;
} fe_study_bc;

typedef struct fe_study {
    char *inp;               /* as configured */
    char inp_path[2048];     /* resolved against the config's directory */
    int units;               /* fe_units */
    fe_modes_opts modes;
    fe_study_bc *bcs;
    int nbc;
    fe_bc_extra extra[FE_MAX_STUDY_BC];
    char *couplings;         /* comma separated */
    char *condensed_file;
    int vtu, vtu_modes;
    fe_mesh *mesh;           /* read, in SI */
} fe_study;

extern const sq_schema fe_study_schema;
int fe_study_load(const char *path, const char *const *sets, int nsets, fe_study *s, sq_error *err);
void fe_study_free(fe_study *s);
#endif

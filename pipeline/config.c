/* config.c: the pipeline's configuration, the vehicle config's pipeline.* keys, in its own
 * struct (the MBD's schema leaves the section to this one). */
#include "pl.h"

#include <stddef.h>
#include <string.h>

#define P(f) offsetof(pl_config, f)

static const sq_key keys[] = {
    {"pipeline.corner_config", SQ_T_STR, "", 0, 0, 0, P(corner_config), 0, 0, 0,
     "corner_compact_ehps.yaml", NULL, NULL, "the FE corner study (a squeal cea config), relative to this file"},
    {"pipeline.knuckle_condense", SQ_T_STR, "", 0, 0, 0, P(knuckle_condense), 0, 0, 0,
     "benchmarks/knuckle_condense.yaml", NULL, NULL,
     "condensation study of the knuckle mesh the MBD takes its knuckle stiffness from (\"\": beam knuckle)"},
    {"pipeline.bridge_file", SQ_T_STR, "", 0, 0, 0, P(bridge_file), 0, 0, 0, NULL, NULL,
     NULL, "squeal.bridge/1 file whose cases replace the vehicle and MBD stages (absent: run them)"},
    {"pipeline.side", SQ_T_ENUM, "", 0, 0, 0, P(side), 0, 0, 0, "left",
     (const char *const[]){"left", "right", NULL}, NULL, "the corner the FE model stands for"},
    {"pipeline.suspension", SQ_T_ENUM, "", 0, 0, 0, P(suspension), 0, 0, 0, "held",
     (const char *const[]){"held", "coupled", NULL}, NULL,
     "held: the corner's connections at the MBD's displacements; coupled: held by the suspension's links instead (their "
     "stiffness at the case's equilibrium, mbd.suspension; no link masses)"},
    {"pipeline.corner_mesh", SQ_T_ENUM, "", 0, 0, 0, P(corner_mesh), 0, 0, 0, "generate",
     (const char *const[]){"generate", "config", NULL}, NULL,
     "generate: mesh the corner from brake.front with Gmsh (OUT/corner/); config: the corner config's mesh.inp"},
    {"pipeline.corner_level", SQ_T_ENUM, "", 0, 0, 0, P(corner_level), 0, 0, 0, "medium",
     (const char *const[]){"coarse", "medium", "fine", "draft", NULL}, NULL,
     "mesh level of the generated corner (draft: coarser than coarse, to try a study's set-up; not for results)"},
    {"pipeline.corner_geo", SQ_T_STR, "", 0, 0, 0, P(corner_geo), 0, 0, 0,
     "../data/meshes/corner.geo", NULL, NULL,
     "the corner's Gmsh recipe, relative to this file (its joints: corner_model.inp beside it)"},
    {"pipeline.attribution", SQ_T_BOOL, "", 0, 0, 0, P(attribution), 0, 0, 0, "true",
     NULL, NULL, "each input of a case alone on the reference case's state (attribution.csv)"},
    {"pipeline.reference_case", SQ_T_STR, "", 0, 0, 0, P(reference_case), 0, 0, 0, NULL,
     NULL, NULL, "the case the others are compared with (absent: the first straight case of the same loads)"},
    {"pipeline.reuse", SQ_T_BOOL, "", 0, 0, 0, P(reuse), 0, 0, 0, "true", NULL, NULL,
     "the cases of a run start from its basis case's solution (the reference case, else the first straight one): the "
     "static step from its contact state, with corner.cea.ritz_tol > 0 the real modes by subspace iteration from "
     "its modes (accepted by corner.cea.ritz_tol, else Lanczos); results agree with solving each case alone within the solvers' tolerances"},
    {"pipeline.three_js_dir", SQ_T_STR, "", 0, 0, 0, P(three_js_dir), 0, 0, 0, PL_THREE_JS_DIR, NULL, NULL,
     "where three.js is (three.min.js, examples/js/controls/OrbitControls.js; Debian libjs-three): copied into the "
     "run directory's viewer/ for the report's 3-D viewer"},
    {"pipeline.squeal_band_hz", SQ_T_VEC, "Hz", 0, 1e6, 0, P(squeal_band_hz),
     P(n_band), 2, 2, "[3189, 3389]", NULL, NULL,
     "measured squeal band (seed 001: 3289 Hz +- 100 Hz)"},
};

/* every other top-level section belongs to the vehicle's schema (mbd/vehicle_config.c) */
static const char *const foreign[] = {"*", NULL};
const sq_schema pl_schema = {"pipeline", keys, sizeof keys / sizeof keys[0], sizeof(pl_config), foreign};

int pl_config_load(const char *path, const char *const *sets, int nsets, pl_config *pc, sq_error *err)
{
    sq_doc *doc = NULL;
    int rc, i;
    memset(pc, 0, sizeof *pc);
    if ((rc = sq_doc_load_file(path, &doc, err)) != SQ_OK) return rc;
    for (i = 0; i < nsets; i++)
        if ((rc = sq_doc_override(doc, &pl_schema, sets[i], err)) != SQ_OK) goto done;
    rc = sq_schema_fill(&pl_schema, sq_doc_root(doc), "", pc, err);
    if (rc == SQ_OK && pc->suspension == 1 && pc->bridge_file && *pc->bridge_file)
        rc = sq_doc_error(doc, err, "pipeline.suspension", "coupled", "held with pipeline.bridge_file",
                          "the links come from the MBD stage's axle; a bridge file has displacements only");
    if (rc == SQ_OK && pc->suspension == 1 && pc->attribution)
        rc = sq_doc_error(doc, err, "pipeline.suspension", "coupled", "held with pipeline.attribution (or set it false)",
                          "the attribution puts each held connection's displacement alone on the reference; coupled "
                          "connections have none");
done:
    sq_doc_free(&doc);
    if (rc != SQ_OK) pl_config_free(pc);
    return rc;
}

void pl_config_free(pl_config *pc)
{
    if (pc) sq_schema_free(&pl_schema, pc);
}

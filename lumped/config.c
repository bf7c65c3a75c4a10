/* config.c: the schema tables of the lumped models, config loading with --set, and the checks
 * that need more than one key. */
#include "lm.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

const char *const lm_model_names[] = {"drum_shoe", "pad_on_belt", NULL};

#define INF HUGE_VAL
#define OFF(f) offsetof(lm_config, f)

/* Keys shared by both models: sweep and transient. */
#define LM_COMMON_KEYS(INITIAL_KEY, INITIAL_UNIT, INITIAL_DEF)                                  \
    {"model", SQ_T_ENUM, "", 0, 0, 0, OFF(model), 0, 0, 0, "drum_shoe", lm_model_names, NULL,   \
     "which lumped model: drum_shoe (seed 000) or pad_on_belt"},                                \
    {"contact.friction_coefficient", SQ_T_NUM, "-", 0, 2, SQ_REQ, OFF(mu), 0, 0, 0, NULL, NULL, \
     NULL, "friction coefficient mu of the transient run"},                                    \
    {"sweep.friction_coefficient.from", SQ_T_NUM, "-", 0, 2, 0, OFF(mu_from), 0, 0, 0, "0",    \
     NULL, NULL, "first mu of the CEA sweep"},                                                  \
    {"sweep.friction_coefficient.to", SQ_T_NUM, "-", 0, 2, 0, OFF(mu_to), 0, 0, 0, "0.5", NULL, \
     NULL, "last mu of the CEA sweep"},                                                         \
    {"sweep.friction_coefficient.step", SQ_T_NUM, "-", 0, 2, SQ_LO_OPEN, OFF(mu_step), 0, 0, 0, \
     "0.01", NULL, NULL, "mu step of the CEA sweep"},                                           \
    {"sweep.critical_mu_max", SQ_T_NUM, "-", 0, 10, SQ_LO_OPEN, OFF(mu_crit_max), 0, 0, 0, "2", \
     NULL, NULL, "the critical-mu search looks in [0, this]"},                                  \
    {"transient.enabled", SQ_T_BOOL, "", 0, 0, 0, OFF(transient), 0, 0, 0, "true", NULL, NULL,  \
     "run the nonlinear transient"},                                                            \
    {"transient.duration_s", SQ_T_NUM, "s", 0, 100, SQ_LO_OPEN, OFF(duration), 0, 0, 0, "0.25", \
     NULL, NULL, "length of the transient run"},                                                \
    {INITIAL_KEY, SQ_T_VEC, INITIAL_UNIT, -10, 10, 0, OFF(initial), OFF(n_initial), 2, 2,       \
     INITIAL_DEF, NULL, NULL, "initial displacement of the two DOFs (velocity zero)"},          \
    {"transient.sample_rate_hz", SQ_T_NUM, "Hz", 100, 1e7, 0, OFF(sample_rate), 0, 0, 0,        \
     "40000", NULL, NULL, "output sampling rate (PSD and plots)"},                              \
    {"transient.psd_segment", SQ_T_INT, "samples", 64, 1048576, 0, OFF(psd_segment), 0, 0, 0,   \
     "4096", NULL, NULL, "Welch segment length, a power of two"},                               \
    {"transient.relative_tolerance", SQ_T_NUM, "-", 1e-12, 1e-3, 0, OFF(rtol), 0, 0, 0, "1e-8", \
     NULL, NULL, "Dormand-Prince error control, relative"}

static const sq_key drum_keys[] = {
    LM_COMMON_KEYS("transient.initial_rad", "rad", "[0.001, 0]"),
    {"shoe.inertia_kgm2", SQ_T_VEC, "kg m^2", 0, INF, SQ_REQ | SQ_LO_OPEN, OFF(drum.inertia),
     OFF(n_inertia), 2, 2, NULL, NULL, NULL, "[I1, I2] moments of inertia about the two axes"},
    {"shoe.torsion_stiffness_Nm_per_rad", SQ_T_VEC, "N m/rad", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(drum.stiffness), OFF(n_stiffness), 2, 2, NULL, NULL, NULL, "[Kr1, Kr2]"},
    {"shoe.torsion_damping_Nms_per_rad", SQ_T_VEC, "N m s/rad", 0, INF, SQ_REQ,
     OFF(drum.damping), OFF(n_damping), 2, 2, NULL, NULL, NULL, "[Cr1, Cr2]"},
    {"shoe.axis_angle_deg", SQ_T_NUM, "deg", 0, 180, SQ_REQ | SQ_LO_OPEN | SQ_HI_OPEN,
     OFF(drum.alpha_deg), 0, 0, 0, NULL, NULL, NULL, "alpha, angle between the two torsion axes"},
    {"contact.stiffness_N_per_m", SQ_T_NUM, "N/m", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(drum.k_contact), 0, 0, 0, NULL, NULL, NULL, "contact stiffness k"},
    {"contact.normal_force_N", SQ_T_NUM, "N", 0, INF, SQ_REQ, OFF(drum.normal_force), 0, 0, 0,
     NULL, NULL, NULL, "contact force N"},
    {"contact.sliding_velocity_m_per_s", SQ_T_NUM, "m/s", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(drum.sliding_velocity), 0, 0, 0, NULL, NULL, NULL, "drum sliding velocity V_B"},
    {"contact.pressure_centre_m", SQ_T_NUM, "m", -1, 1, SQ_REQ, OFF(drum.d), 0, 0, 0, NULL,
     NULL, NULL, "d, centre of contact pressure from the CG"},
    {"contact.lever_factor", SQ_T_NUM, "-", 0, 100, SQ_LO_OPEN, OFF(drum.lever), 0, 0, 0, "2",
     NULL, NULL, "lambda in M_f = mu k (lambda d)^2 sin(alpha) sin r"},
    {"sweep.pressure_centre_m", SQ_T_VEC, "m", -1, 1, 0, OFF(d_list), OFF(n_d), 1, LM_MAX_SWEEP,
     NULL, NULL, NULL, "pressure centres d of the CEA sweep (default: contact.pressure_centre_m)"},
};

static const sq_key belt_keys[] = {
    LM_COMMON_KEYS("transient.initial_m", "m", "[0, 1e-6]"),
    {"mass_kg", SQ_T_NUM, "kg", 0, INF, SQ_REQ | SQ_LO_OPEN, OFF(belt.mass), 0, 0, 0, NULL,
     NULL, NULL, "m, the pad mass"},
    {"springs.stiffness_N_per_m", SQ_T_VEC, "N/m", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(belt.k_spring), OFF(n_kspring), 2, 2, NULL, NULL, NULL, "[k1, k2]"},
    {"springs.angle_deg", SQ_T_VEC, "deg", 0, 180, SQ_REQ | SQ_LO_OPEN | SQ_HI_OPEN,
     OFF(belt.angle_deg), OFF(n_angle), 2, 2, NULL, NULL, NULL,
     "[a1, a2], spring angles from the belt direction towards the normal"},
    {"damping_Ns_per_m", SQ_T_NUM, "N s/m", 0, INF, 0, OFF(belt.damping), 0, 0, 0, "0", NULL,
     NULL, "c, viscous damping in x and y"},
    {"contact.stiffness_N_per_m", SQ_T_NUM, "N/m", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(belt.k_contact), 0, 0, 0, NULL, NULL, NULL, "k3, normal contact stiffness"},
    {"contact.normal_force_N", SQ_T_NUM, "N", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(belt.normal_force), 0, 0, 0, NULL, NULL, NULL, "N0, the preload"},
    {"contact.belt_velocity_m_per_s", SQ_T_NUM, "m/s", 0, INF, SQ_REQ | SQ_LO_OPEN,
     OFF(belt.belt_velocity), 0, 0, 0, NULL, NULL, NULL, "v, belt velocity in +x"},
};

const sq_schema lm_drum_schema = {"drum_shoe", drum_keys, sizeof drum_keys / sizeof drum_keys[0],
                                  sizeof(lm_config), NULL};
const sq_schema lm_belt_schema = {"pad_on_belt", belt_keys, sizeof belt_keys / sizeof belt_keys[0],
                                  sizeof(lm_config), NULL};

const sq_schema *lm_config_schema(const lm_config *cfg)
{
    return cfg->model == LM_PAD_ON_BELT ? &lm_belt_schema : &lm_drum_schema;
}

/* The model named by the last "model=" override, else by the file, else the drum shoe. */
static int pick_model(const sq_doc *doc, const char *const *sets, int nsets, sq_error *err)
{
    const sq_node *m = sq_node_get(sq_doc_root(doc), "model");
    const char *name = m && m->kind == SQ_NODE_SCALAR ? m->text : NULL;
    const char *file = sq_doc_path(doc);
    int line = m ? m->line : 0, col = m ? m->col : 0, i;
    for (i = 0; i < nsets; i++)
        if (strncmp(sets[i], "model=", 6) == 0) {
            name = sets[i] + 6;
            file = "--set model";
            line = col = 0;
        }
    if (!name) {
        if (m) return sq_error_set(err, SQ_ERR_INPUT, file, line, col, "model",
                                   sq_node_kind_name(m), "drum_shoe or pad_on_belt", NULL);
        return LM_DRUM_SHOE;
    }
    for (i = 0; lm_model_names[i]; i++)
        if (strcmp(name, lm_model_names[i]) == 0) return i;
    return sq_error_set(err, SQ_ERR_INPUT, file, line, col, "model", name,
                        "drum_shoe or pad_on_belt", NULL);
}

static int check(lm_config *c, const char *file, sq_error *err)
{
    if (c->mu_to < c->mu_from) {
        char v[64];
        snprintf(v, sizeof v, "%g", c->mu_to);
        return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, "sweep.friction_coefficient.to", v,
                            ">= sweep.friction_coefficient.from", NULL);
    }
    if ((c->mu_to - c->mu_from) / c->mu_step > 100000.0)
        return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, "sweep.friction_coefficient.step",
                            NULL, NULL, "more than 100000 sweep points");
    if (c->psd_segment & (c->psd_segment - 1)) {
        char v[32];
        snprintf(v, sizeof v, "%d", c->psd_segment);
        return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, "transient.psd_segment", v,
                            "a power of two", NULL);
    }
    if (c->duration * c->sample_rate > 5e7)
        return sq_error_set(err, SQ_ERR_INPUT, file, 0, 0, "transient.duration_s", NULL, NULL,
                            "duration x sample rate gives more than 5e7 samples");
    if (c->model == LM_DRUM_SHOE) {
        if (c->n_d == 0) {
            c->d_list[0] = c->drum.d;
            c->n_d = 1;
        }
    } else {
        c->n_d = 1;
        c->d_list[0] = 0.0;
    }
    return SQ_OK;
}

int lm_config_load(const char *path, const char *const *sets, int nsets, lm_config *cfg,
                   sq_error *err)
{
    sq_doc *doc = NULL;
    const sq_schema *s;
    int rc, i, model;
    memset(cfg, 0, sizeof *cfg);
    if ((rc = sq_doc_load_file(path, &doc, err)) != SQ_OK) return rc;
    model = pick_model(doc, sets, nsets, err);
    if (model < 0) {
        rc = model;
        goto done;
    }
    s = model == LM_PAD_ON_BELT ? &lm_belt_schema : &lm_drum_schema;
    for (i = 0; i < nsets; i++)
        if ((rc = sq_doc_override(doc, s, sets[i], err)) != SQ_OK) goto done;
    if ((rc = sq_schema_fill(s, sq_doc_root(doc), "", cfg, err)) != SQ_OK) goto done;
    rc = check(cfg, path, err);
done:
    sq_doc_free(&doc);
    return rc;
}
